#include "rtlplan/task/replay.h"

#include <cmath>

namespace rtlplan::task {

ReplayResult Replay(Planner& planner, const spec::Timeline& timeline,
                    const Assumptions& assumptions,
                    const std::function<void(const ReplayEvent&)>& on_change) {
  ReplayResult result;
  planner.Reset();
  WordJudge judge(planner);
  const PlannerConfig& c = planner.config();
  const long ticks = static_cast<long>(std::floor(timeline.duration * timeline.rate + 1e-9));
  Valuation sigma = 0;
  std::size_t next_event = 0;
  int running = -1;             // the behaviour running since the last tick
  double started = 0.0;         // when its instance started
  bool have_last = false;       // a previous letter exists (for transition constraints)
  Valuation last_sigma = 0;     // the previous letter, for the assumptions
  int last_behaviour = -1;
  std::size_t position = 0;
  Decision previous;
  Valuation previous_sigma = 0;
  for (long k = 0; k <= ticks; ++k) {
    const double now = static_cast<double>(k) / timeline.rate;
    while (next_event < timeline.events.size() && timeline.events[next_event].t <= now + 1e-9) {
      for (const auto& [obs, value] : timeline.events[next_event].set) {
        sigma = value ? (sigma | (Valuation{1} << obs)) : (sigma & ~(Valuation{1} << obs));
      }
      ++next_event;
    }
    // A reach completes its reach time after its instance started.
    const bool complete = running < 0 || !c.durative[static_cast<std::size_t>(running)] ||
                          now - started >= timeline.reach_time[static_cast<std::size_t>(running)] - 1e-9;
    const Decision d = planner.Tick(sigma, complete);
    if (d.stepped) {
      // The assumptions relate each letter to the next one's observations.
      if (have_last && result.assumption_broken_at < 0) {
        std::size_t broken = 0;
        if (!assumptions.Allows(position - 1, last_sigma, last_behaviour, d.letter_sigma_u,
                                &broken)) {
          result.assumption_broken_at = now;
          result.assumption_broken = assumptions.text(broken);
        }
      }
      judge.Letter(d.letter_sigma_u, d.letter_behaviour);
      have_last = true;
      last_sigma = d.letter_sigma_u;
      last_behaviour = d.letter_behaviour;
      ++position;
    }
    if (d.new_instance) started = now;
    if (d.status == PlanStatus::kDeadlock) ++result.deadlock_ticks;
    if (on_change && (k == 0 || d.behaviour != previous.behaviour ||
                      d.status != previous.status || sigma != previous_sigma)) {
      on_change(ReplayEvent{k, now, sigma, d});
    }
    running = d.behaviour;
    previous = d;
    previous_sigma = sigma;
  }
  result.ticks = ticks + 1;
  // The last letter against the observations of the period still running, and
  // those observations against the invariants.
  if (have_last && result.assumption_broken_at < 0) {
    std::size_t broken = 0;
    if (!assumptions.Allows(position - 1, last_sigma, last_behaviour, planner.state().sigma_u,
                            &broken)) {
      result.assumption_broken_at = timeline.duration;
      result.assumption_broken = assumptions.text(broken);
    }
  }
  if (result.assumption_broken_at < 0 && !assumptions.empty() &&
      !assumptions.Possible(planner.state().sigma_u)) {
    result.assumption_broken_at = timeline.duration;
    result.assumption_broken = "an invariant, by the observations at the end of the timeline";
  }
  result.word = judge.Finish(planner.state());
  return result;
}

}  // namespace rtlplan::task
