#include "rtlplan/runtime/tick_timer.h"

#include <sys/resource.h>

#include <chrono>

namespace rtlplan::runtime {

const char* TickCauseName(TickCause cause) noexcept {
  switch (cause) {
    case TickCause::kController:
      return "controller";
    case TickCause::kPreempted:
      return "preempted";
    case TickCause::kPageFaults:
      return "page faults";
  }
  return "controller";
}

ThreadUsage ThreadUsage::Now() noexcept {
  ThreadUsage u;
  rusage ru{};
  if (getrusage(RUSAGE_THREAD, &ru) == 0) {
    u.involuntary_switches = ru.ru_nivcsw;
    u.page_faults = ru.ru_minflt + ru.ru_majflt;
  }
  return u;
}

namespace {
std::int64_t NowNs() noexcept {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
}  // namespace

void TickTimer::Arm() noexcept {
  armed_ = ThreadUsage::Now();
  last_ = armed_;
}

void TickTimer::Begin() noexcept { begin_ns_ = NowNs(); }

TickTimer::Tick TickTimer::End() noexcept {
  Tick tick;
  tick.us = static_cast<float>(NowNs() - begin_ns_) * 1e-3f;
  if (tick.us > kSlowTickUs) {
    tick.slow = true;
    const ThreadUsage now = ThreadUsage::Now();
    tick.cause = now.involuntary_switches > last_.involuntary_switches ? TickCause::kPreempted
                 : now.page_faults > last_.page_faults                 ? TickCause::kPageFaults
                                                                       : TickCause::kController;
    last_ = now;
  }
  return tick;
}

ThreadUsage TickTimer::Totals() const noexcept {
  const ThreadUsage now = ThreadUsage::Now();
  return {now.involuntary_switches - armed_.involuntary_switches,
          now.page_faults - armed_.page_faults};
}

}  // namespace rtlplan::runtime
