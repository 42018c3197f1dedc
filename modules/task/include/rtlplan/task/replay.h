#pragma once
/// @file
/// A discrete replay: the planner driven by a timeline of observations
/// (`rtlplan plan`), without a robot. Reach behaviours take the timeline's reach
/// time from the start of their instance (planner.h): a reach that the planner
/// chooses again after it completed takes its reach time again, and one that goes
/// on across a change of observations keeps its start. The run's word is judged as
/// in closed loop (WordJudge), and the environment assumptions on it.
///
/// Allocates: yes (O(1) in the length of the timeline beyond the planner).
/// Throws: no (the timeline was checked when loaded).
#include <cstdint>
#include <functional>
#include <string>

#include "rtlplan/spec/spec.h"
#include "rtlplan/task/analysis.h"
#include "rtlplan/task/planner.h"

namespace rtlplan::task {

/// A tick of the replay where the behaviour, the status or the observations changed.
struct ReplayEvent {
  long tick = 0;
  double t = 0;  ///< s
  Valuation sigma_u = 0;
  Decision decision;
};

struct ReplayResult {
  long ticks = 0;           ///< ticks replayed
  WordVerdict word;         ///< the spec on the replayed word and its planned continuation
  long deadlock_ticks = 0;  ///< ticks where the planner said kDeadlock
  double assumption_broken_at = -1;  ///< s, -1 if every assumption held
  std::string assumption_broken;     ///< the assumption that broke first
  /// No violation, no deadlock, every assumption held, continuation accepted.
  bool all_hold() const noexcept {
    return word.satisfied() && deadlock_ticks == 0 && assumption_broken_at < 0;
  }
};

/// Replays `timeline` from the planner's initial state (it is Reset first), calling
/// `on_change` at every tick where something a reader wants to see changed (the
/// planner can explain itself there).
ReplayResult Replay(Planner& planner, const spec::Timeline& timeline,
                    const Assumptions& assumptions,
                    const std::function<void(const ReplayEvent&)>& on_change = {});

}  // namespace rtlplan::task
