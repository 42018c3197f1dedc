#pragma once
// Shared shape of rtlplan's benchmarks (docs/style.md §6): warm up, then time every call
// and report p50, p99 and worst per call and allocations per call, next to the
// budget from docs/architecture.md §8.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "rtlplan/testing/alloc_counter.h"

namespace rtlplan::bench {

/// Times `op` once per iteration; `budget_us` is the budget of docs/architecture.md §8 (0: none).
template <class Op>
void TimePerCall(benchmark::State& state, Op&& op, double budget_us) {
  for (int i = 0; i < 3; ++i) op();  // warm-up: caches, lazy tables
  std::vector<double> ns;
  ns.reserve(1 << 16);
  std::uint64_t allocs = 0, calls = 0;
  for (auto _ : state) {
    const std::uint64_t a0 = testing::ThreadAllocationCount();
    const auto t0 = std::chrono::steady_clock::now();
    op();
    const auto t1 = std::chrono::steady_clock::now();
    allocs += testing::ThreadAllocationCount() - a0;
    ++calls;
    if (ns.size() < ns.capacity()) {
      ns.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count());
    }
  }
  std::sort(ns.begin(), ns.end());
  auto pct = [&](double p) {
    return ns.empty() ? 0.0 : ns[std::min(ns.size() - 1, static_cast<std::size_t>(p * ns.size()))];
  };
  state.counters["p50_us"] = pct(0.50) / 1e3;
  state.counters["p99_us"] = pct(0.99) / 1e3;
  state.counters["max_us"] = ns.empty() ? 0.0 : ns.back() / 1e3;
  state.counters["allocs/call"] = calls ? static_cast<double>(allocs) / calls : 0.0;
  if (budget_us > 0) {
    state.counters["budget_us"] = budget_us;
    state.SetLabel(pct(0.50) / 1e3 <= budget_us ? "within budget" : "OVER BUDGET");
  }
}

/// Reads a whole file of the repository.
inline std::string ReadSource(const std::string& relative) {
  std::ifstream in(std::string(RTLPLAN_SOURCE_DIR) + "/" + relative);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace rtlplan::bench
