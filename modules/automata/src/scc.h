#pragma once
// Strongly connected components (iterative Tarjan), shared by the
// postprocessing passes, emptiness checks and acceptance of lasso words.
#include <cstdint>
#include <vector>

namespace rtlplan::automata {

struct SccResult {
  std::vector<std::uint32_t> component;  // per vertex; components in reverse topological order
  std::uint32_t count = 0;
};

/// `for_each_succ(v, visit)` must call `visit(w)` for each successor w of v.
template <class Succ>
SccResult ComputeSccs(std::uint32_t n, Succ&& for_each_succ) {
  constexpr std::uint32_t kUnvisited = 0xffffffffu;
  SccResult r;
  r.component.assign(n, kUnvisited);
  std::vector<std::uint32_t> index(n, kUnvisited), low(n, 0), stack;
  std::vector<char> on_stack(n, 0);
  std::uint32_t next_index = 0;
  struct Frame {
    std::uint32_t v;
    std::vector<std::uint32_t> succ;
    std::size_t pos;
  };
  std::vector<Frame> call;
  for (std::uint32_t root = 0; root < n; ++root) {
    if (index[root] != kUnvisited) continue;
    auto push = [&](std::uint32_t v) {
      index[v] = low[v] = next_index++;
      stack.push_back(v);
      on_stack[v] = 1;
      Frame f{v, {}, 0};
      for_each_succ(v, [&](std::uint32_t w) { f.succ.push_back(w); });
      call.push_back(std::move(f));
    };
    push(root);
    while (!call.empty()) {
      Frame& f = call.back();
      if (f.pos < f.succ.size()) {
        const std::uint32_t w = f.succ[f.pos++];
        if (index[w] == kUnvisited) {
          push(w);
        } else if (on_stack[w]) {
          low[f.v] = std::min(low[f.v], index[w]);
        }
        continue;
      }
      const std::uint32_t v = f.v;
      if (low[v] == index[v]) {
        while (true) {
          const std::uint32_t w = stack.back();
          stack.pop_back();
          on_stack[w] = 0;
          r.component[w] = r.count;
          if (w == v) break;
        }
        ++r.count;
      }
      call.pop_back();
      if (!call.empty()) low[call.back().v] = std::min(low[call.back().v], low[v]);
    }
  }
  return r;
}

/// Per vertex, whether it lies on a cycle (its SCC has an inner edge).
template <class Succ>
std::vector<char> OnCycle(std::uint32_t n, Succ&& for_each_succ) {
  const SccResult s = ComputeSccs(n, for_each_succ);
  std::vector<char> cyclic(s.count, 0);
  for (std::uint32_t v = 0; v < n; ++v) {
    for_each_succ(v, [&](std::uint32_t w) {
      if (s.component[w] == s.component[v]) cyclic[s.component[v]] = 1;
    });
  }
  std::vector<char> out(n);
  for (std::uint32_t v = 0; v < n; ++v) out[v] = cyclic[s.component[v]];
  return out;
}

}  // namespace rtlplan::automata
