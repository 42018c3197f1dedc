#pragma once
/// @file
/// The controller's time per 1 ms tick, and why a slow tick was slow.
///
/// `Begin` and `End` bracket the controller's work of one tick (the task planner, the
/// motion step, the output stage) with the steady clock (about 25 ns each). A tick longer
/// than `kSlowTickUs` is rare, and only then is the thread's resource usage read
/// (`getrusage(RUSAGE_THREAD)`, about 1.5 µs): an involuntary context switch since the
/// previous reading says the operating system ran another thread on the loop's core (the
/// machine, not the controller); a page fault, that the tick touched memory for the first
/// time; neither, that the controller itself took the time. `Arm` takes the first reading
/// (call it after the warm-up), `Totals` the counts since then.
///
/// Allocates: no.  Throws: no.
#include <cstdint>

namespace rtlplan::runtime {

/// µs: a tick this long (a fiftieth of the 1 ms period, ~20x the controller's usual cost) is
/// looked into.
inline constexpr float kSlowTickUs = 20.0f;

/// Why a tick took as long as it did.
enum class TickCause : std::uint8_t {
  kController,  ///< none of the causes below: the controller's own work
  kPreempted,   ///< the OS switched the loop's thread out (another process had the core)
  kPageFaults,  ///< the thread took page faults (memory touched for the first time)
};

/// "controller", "preempted" or "page faults".
const char* TickCauseName(TickCause cause) noexcept;

/// The thread's usage counters at one instant.
struct ThreadUsage {
  std::int64_t involuntary_switches = 0;  ///< ru_nivcsw
  std::int64_t page_faults = 0;           ///< ru_minflt + ru_majflt
  static ThreadUsage Now() noexcept;
};

class TickTimer {
 public:
  struct Tick {
    float us = 0;                              ///< the controller's time this tick, µs
    bool slow = false;                         ///< longer than kSlowTickUs
    TickCause cause = TickCause::kController;  ///< valid when slow
  };
  /// The baseline reading: the counts in Totals and a slow tick's cause start here.
  void Arm() noexcept;
  void Begin() noexcept;
  Tick End() noexcept;
  /// Counts since Arm (reads the usage now).
  ThreadUsage Totals() const noexcept;

 private:
  std::int64_t begin_ns_ = 0;
  ThreadUsage armed_, last_;
};

}  // namespace rtlplan::runtime
