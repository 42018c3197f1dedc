#include "rtlplan/runtime/recorder.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace rtlplan::runtime {

double BarrierClearance(const sim::Shape& s, double margin, const Vec3& x) noexcept {
  switch (s.kind) {
    case sim::Shape::Kind::kPlane:
      return s.axis.dot(x) - s.axis.dot(s.center) - margin;
    case sim::Shape::Kind::kBox:
    case sim::Shape::Kind::kPatch:
      return x.z() - sim::TopOf(s) - margin;
    case sim::Shape::Kind::kSphere:
      return (x - s.center).norm() - s.radius - margin;
    case sim::Shape::Kind::kCylinder:
    case sim::Shape::Kind::kCapsule: {
      const double along = std::clamp((x - s.center).dot(s.axis), -s.half_length, s.half_length);
      return (x - (s.center + along * s.axis)).norm() - s.radius - margin;
    }
  }
  return 0.0;
}

bool RunResult::deadlines_met() const noexcept {
  for (const ReachEpisode& r : reaches) {
    if (r.judged() && !r.met()) return false;
  }
  return true;
}

int RunResult::reaches_met() const noexcept {
  int n = 0;
  for (const ReachEpisode& r : reaches) n += r.judged() && r.met();
  return n;
}

int RunResult::reaches_judged() const noexcept {
  int n = 0;
  for (const ReachEpisode& r : reaches) n += r.judged();
  return n;
}

int RunResult::pushes_recovered() const noexcept {
  int n = 0;
  for (const PushRecovery& p : pushes) n += p.recovered_at >= 0;
  return n;
}

int RunResult::pushes_judged() const noexcept {
  int n = 0;
  for (const PushRecovery& p : pushes) n += p.judged;
  return n;
}

namespace {

// Writes every element of a vector's reserved room once (and leaves it as it was).
template <class T>
void Prefault(std::vector<T>& v) {
  const std::size_t n = v.size();
  v.resize(v.capacity());
  v.resize(n);
}

std::string Fixed(double v, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, v);
  return buffer;
}

// How the run switched (RunResult::switching): the first choice at the start is not a
// switch; a stay in B between A and A counts towards the shortest unless B was a reach
// that completed (met, or past its deadline) before the switch, or an event the world
// took (in the stay or the second before it) explains it. The rate counts every switch.
Switching JudgeSwitching(const RunResult& r, const spec::Spec& spec) {
  constexpr double kEventExplains = 1.0;  // s before a stay in which an event explains it
  Switching out;
  const auto& sw = r.switches;
  const std::size_t first =
      !sw.empty() && sw.front().first < kPlannerTicks * kLoopPeriod - 1e-12 ? 1 : 0;
  out.count = r.switch_count - static_cast<int>(first);
  for (std::size_t i = first, j = first; j < sw.size(); ++j) {
    while (sw[j].first - sw[i].first >= 1.0 - 1e-9) ++i;
    const int n = static_cast<int>(j - i + 1);
    if (n > out.most_in_a_second) {
      out.most_in_a_second = n;
      out.most_at = sw[i].first;
    }
  }
  std::size_t e = 0;   // reach episodes, by start
  std::size_t ev = 0;  // events
  for (std::size_t i = 1; i + 1 < sw.size(); ++i) {
    const int b = sw[i].second;
    const double from = sw[i].first, to = sw[i + 1].first;
    if (sw[i - 1].second != sw[i + 1].second) continue;
    bool completed = false;
    if (b >= 0 && static_cast<std::size_t>(b) < spec.behaviours.size() &&
        spec.behaviours[static_cast<std::size_t>(b)].durative()) {
      while (e < r.reaches.size() && r.reaches[e].start < from - 1e-12) ++e;
      for (std::size_t k = e; k < r.reaches.size() && r.reaches[k].start < to - 1e-12; ++k) {
        const ReachEpisode& ep = r.reaches[k];
        if (ep.behaviour != b) continue;
        completed = completed || (ep.reached_at >= 0 && ep.reached_at <= to + 1e-9) ||
                    ep.start + ep.deadline <= to + 1e-9;
      }
    }
    if (completed) continue;
    // An event the world took in the stay, or in the second before it (a camera's latency,
    // a debounce), explains it: the world changed, and the planner followed. The events are
    // in the order applied (a live one, stamped with its tick, may come before a scheduled
    // one of the millisecond before): scanned from a start that only moves forward.
    while (ev < r.events.size() && r.events[ev].t < from - kEventExplains - 0.01) ++ev;
    bool explained = false;
    for (std::size_t k = ev; k < r.events.size() && r.events[k].t <= to + 1e-9 && !explained; ++k)
      explained = k >= r.event_effect.size() || r.event_effect[k] == nullptr;
    if (explained) continue;
    if (!out.shortest_back || to - from < *out.shortest_back) {
      out.shortest_back = to - from;
      out.shortest_back_at = from;
      out.shortest_back_behaviour = b;
    }
  }
  return out;
}

}  // namespace

std::vector<Verdict> RunResult::Verdicts() const {
  std::vector<Verdict> out;
  // The spec, on the run's word and its planned continuation.
  {
    Verdict v{"spec", word.satisfied(), "", std::nullopt, ""};
    const std::string n = std::to_string(letters.size());
    if (word.violated) {
      v.detail = "violated: letter " + std::to_string(word.violated_at + 1) +
                 " of the run (t = " + Fixed(violated_at, 3) + " s) leaves every automaton state";
    } else if (word.deadlocked) {
      v.detail = "the run's " + n +
                 " letters violate nothing, but it ends in a deadlock: no continuation satisfies "
                 "the spec under the last observations";
    } else if (!word.continuation) {
      v.detail = "the run's " + n +
                 " letters violate nothing, but their continuation as planned is not accepted";
    } else {
      v.detail = "the run's " + n +
                 " letters violate nothing, and continued as planned under the last "
                 "observations they satisfy it";
    }
    out.push_back(std::move(v));
  }
  if (!assumptions.empty()) {
    Verdict v{"environment assumptions", assumption_broken_at < 0, "", std::nullopt, ""};
    v.detail = v.holds ? "all " + std::to_string(assumptions.size()) + " held"
                       : "broken at t = " + Fixed(assumption_broken_at, 3) +
                             " s: " + assumption_broken + " (the planner's guarantees assume it)";
    out.push_back(std::move(v));
  }
  {
    int interrupted = 0, unfinished = 0;
    double margin = 1e300;
    // The margin behind the verdict: the smallest over judged reaches of the time left at
    // the deadline (negative: how late), one never reached counting minus the time it ran
    // past its deadline (at most its lateness).
    std::optional<double> worst;
    for (const ReachEpisode& e : reaches) {
      interrupted += e.interrupted;
      unfinished += e.unfinished;
      if (e.judged() && e.met()) margin = std::min(margin, e.start + e.deadline - e.reached_at);
      if (!e.judged()) continue;
      const double m =
          e.start + e.deadline - (e.reached_at >= 0 ? e.reached_at : std::max(e.ended_at, e.start));
      worst = std::min(worst.value_or(m), m);
    }
    Verdict v{"STL deadlines", deadlines_met(), "", std::nullopt, ""};
    v.margin = worst;
    v.unit = "s";
    v.detail = std::to_string(reaches_met()) + " of " + std::to_string(reaches_judged()) + " met";
    if (margin < 1e299)
      v.detail += (reaches_met() < reaches_judged() ? ", smallest margin of those met "
                                                    : ", smallest margin ") +
                  Fixed(margin, 2) + " s";
    int stuck = 0;
    for (const ReachEpisode& e : reaches) {
      if (!e.judged() || e.met() || e.stuck_at < 0) continue;
      if (++stuck > 3) continue;  // the first three; the count below
      const std::string name =
          e.behaviour >= 0 && static_cast<std::size_t>(e.behaviour) < behaviours.size()
              ? behaviours[static_cast<std::size_t>(e.behaviour)]
              : e.target;
      v.detail += "; " + name + " (from " + Fixed(e.start, 2) + " s) stuck " +
                  Fixed(e.stuck_distance, 3) + " m short from t = " + Fixed(e.stuck_at, 2) + " s";
      if (e.stuck_by == ReachEpisode::kNoBarrier) {
        v.detail += ", no barrier near it (the target moved away, or the reach was too slow)";
      } else {
        const auto i = static_cast<std::size_t>(e.stuck_by);
        v.detail += ", held by the barrier of " +
                    (e.stuck_by == ReachEpisode::kWorkspace ? std::string("the workspace")
                     : i < obstacle_names.size()            ? "'" + obstacle_names[i] + "'"
                                                            : std::string("an obstacle")) +
                    " (" + Fixed(e.stuck_clearance * 1e3, 1) +
                    " mm from it; a via point can route round it)";
      }
    }
    if (stuck > 3) v.detail += "; " + std::to_string(stuck - 3) + " more stuck";
    if (interrupted > 0) v.detail += "; " + std::to_string(interrupted) + " ended by a switch";
    if (unfinished > 0) v.detail += "; " + std::to_string(unfinished) + " unfinished at the end";
    out.push_back(std::move(v));
  }
  {
    // The controller's own violations fail it; a push's only when the scenario says so.
    const bool controller = min_barrier_controller >= -1e-6;
    const bool pushed = !pushed_violation || pushed_violation->barrier >= -1e-6;
    Verdict v{"safety barriers", controller && (pushed || !limits.judge_pushed), "", std::nullopt,
              ""};
    double b = min_barrier_controller;
    if (pushed_violation && limits.judge_pushed) b = std::min(b, pushed_violation->barrier);
    if (b < 1e299) v.margin = b;
    v.unit = "m";
    v.detail = min_barrier_controller < 1e299
                   ? "smallest B(x) = " + Fixed(min_barrier_controller, 4) +
                         (pushed_violation ? " under the controller alone" : "")
                   : std::string(pushed_violation ? "no barrier outside the push" : "none");
    if (pushed_violation) {
      const PushedViolation& pv = *pushed_violation;
      const auto i = static_cast<std::size_t>(pv.push);
      v.detail += "; a push drove it to " + Fixed(pv.barrier, 5) + " at t = " + Fixed(pv.t, 3) +
                  " s (the " + (i < pushes.size() ? Fixed(pushes[i].force, 0) : "?") +
                  " N push at " + (i < pushes.size() ? Fixed(pushes[i].start, 2) : "?") + " s; " +
                  (limits.judge_pushed ? "judged: limits pushed_barriers: judge"
                                       : "the push's doing, not judged") +
                  ")";
    }
    out.push_back(std::move(v));
  }
  if (min_person_distance < 1e299) {
    out.push_back({"distance to people", min_person_clearance >= -1e-6,
                   "smallest " + Fixed(min_person_distance, 3) + " m, " +
                       Fixed(min_person_clearance, 3) + " m beyond the margin",
                   min_person_clearance, "m"});
  }
  out.push_back({"planner", deadlock_ticks == 0 && rejected_ticks == 0,
                 std::to_string(deadlock_ticks) + " deadlock ticks, " +
                     std::to_string(rejected_ticks) + " rejected ticks",
                 -static_cast<double>(deadlock_ticks + rejected_ticks), ""});
  {
    // The switching verdict: chattering (many switches a second, or back and forth).
    const Switching& sw = switching;
    const bool rate = sw.most_in_a_second <= limits.switch_rate + 1e-9;
    const bool dwell = !sw.shortest_back || *sw.shortest_back >= limits.dwell - 1e-9;
    Verdict v{"switching", rate && dwell, "", std::nullopt, ""};
    v.margin = limits.switch_rate - sw.most_in_a_second;
    v.unit = "1/s";
    v.detail = std::to_string(sw.count) + (sw.count == 1 ? " switch" : " switches") + ", at most " +
               std::to_string(sw.most_in_a_second) + " in 1 s";
    if (sw.most_in_a_second > 0) v.detail += " (from t = " + Fixed(sw.most_at, 2) + " s)";
    v.detail += " of " + Fixed(limits.switch_rate, 1) + " allowed";
    if (sw.shortest_back) {
      const int b = sw.shortest_back_behaviour;
      v.detail += "; shortest stay switched straight back from " + Fixed(*sw.shortest_back, 3) +
                  " s (" +
                  (b >= 0 && static_cast<std::size_t>(b) < behaviours.size()
                       ? behaviours[static_cast<std::size_t>(b)]
                       : std::string("hold")) +
                  " at " + Fixed(sw.shortest_back_at, 2) + " s) of " + Fixed(limits.dwell, 2) +
                  " s at least";
    }
    out.push_back(std::move(v));
  }
  {
    const std::uint64_t steps = static_cast<std::uint64_t>(std::max(0.0, duration) * 1000.0 + 0.5);
    const double share =
        steps > 0 ? 100.0 * static_cast<double>(qp_relaxed) / static_cast<double>(steps) : 0.0;
    out.push_back({"motion QPs", qp_infeasible == 0,
                   std::to_string(qp_infeasible) +
                       " infeasible (the failures: no safe command, the "
                       "tool held still); " +
                       std::to_string(qp_relaxed) + " (" + Fixed(share, 0) +
                       " % of ticks) with the CLF relaxed, which is expected: a barrier, a surface "
                       "pressed or the speed limit kept the tool off its nominal flow, and safety "
                       "came first",
                   -static_cast<double>(qp_infeasible), ""});
  }
  out.push_back({"output stage", watchdog_trips == 0,
                 std::to_string(watchdog_trips) + " watchdog trips",
                 -static_cast<double>(watchdog_trips), ""});
  for (const sim::WorldGoal& g : goals) {
    out.push_back({g.what, g.achieved == g.total,
                   std::to_string(g.achieved) + " of " + std::to_string(g.total),
                   static_cast<double>(g.achieved) - static_cast<double>(g.total), ""});
  }
  const int unjudged = static_cast<int>(pushes.size()) - pushes_judged();
  out.push_back(
      {"pushes recovered", pushes_recovered() == pushes_judged(),
       std::to_string(pushes_recovered()) + " of " + std::to_string(pushes_judged()) +
           " (back within 1 cm of a nominal motion)" +
           (unjudged > 0
                ? "; " + std::to_string(unjudged) + " not judged (no nominal motion ran after them)"
                : std::string()),
       static_cast<double>(pushes_recovered()) - static_cast<double>(pushes_judged()), ""});
  if (robot) {
    // The robot on the wire: every state within the timeout of the one before.
    const RobotLink& l = *robot;
    const double apart = l.robot_time - l.loop_time;  // > 0: the loop fell behind
    const bool clocks_agree = std::abs(apart) <= l.timeout;
    Verdict v{"robot state", !l.lost && clocks_agree, "",
              std::min(l.timeout - l.longest_gap, l.timeout - std::abs(apart)), "s"};
    if (l.lost) {
      v.detail =
          "lost: " +
          (l.lost_why.empty() ? "nothing on '" + l.topic + "' for " + Fixed(l.timeout * 1e3, 0) +
                                    " ms after " + Fixed(l.lost_at, 3) + " s of the run"
                              : l.lost_why) +
          "; the run ended there";
      v.margin = std::min(*v.margin, -1e-6);
    } else if (!clocks_agree) {
      v.detail = "the loop's clock (1 ms a state: " + Fixed(l.loop_time, 3) +
                 " s) and the robot's (its stamps: " + Fixed(l.robot_time, 3) + " s) parted by " +
                 Fixed(std::abs(apart) * 1e3, 0) + " ms, more than the " +
                 Fixed(l.timeout * 1e3, 0) + " ms timeout: " +
                 (apart > 0 ? "states were skipped, or the robot runs slower than 1 kHz"
                            : "the robot runs faster than 1 kHz") +
                 "; the deadlines were judged on a clock not the robot's";
      v.margin = std::min(*v.margin, -1e-6);
    } else {
      v.detail = "every state within " + Fixed(l.timeout * 1e3, 0) +
                 " ms of the command before it: the longest wait " + Fixed(l.longest_gap * 1e3, 2) +
                 " ms (at " + Fixed(l.longest_at, 3) + " s)";
      if (std::abs(apart) >= 1e-3)
        v.detail += "; the robot's clock " + Fixed(apart * 1e3, 0) +
                    " ms ahead of the loop's (states skipped)";
    }
    out.push_back(std::move(v));
  }
  return out;
}

std::string LoopTiming::Explain() const {
  std::string s = Fixed(max_us, 1) + " µs max at " + Fixed(max_at, 3) + " s";
  if (max_us <= 10.0 * p50_us) return s + ", within 10x the median";
  s += ", " + Fixed(max_us / std::max(p50_us, 1e-3), 0) + "x the median: ";
  if (max_us <= kSlowTickUs)
    return s + "under " + Fixed(kSlowTickUs, 0) +
           " µs, so not looked into (a cache miss or an interrupt)";
  switch (max_cause) {
    case TickCause::kPreempted:
      return s + "the OS preempted the loop's thread (another process had the core; " +
             std::to_string(involuntary_switches) +
             " involuntary context switches in the run), not the controller";
    case TickCause::kPageFaults:
      return s + "the thread took page faults (" + std::to_string(page_faults) +
             " in the run): memory touched for the first time";
    case TickCause::kController:
      break;
  }
  return s + "the controller's own work (no preemption, no page fault)";
}

bool RunResult::all_hold() const {
  for (const Verdict& v : Verdicts()) {
    if (!v.holds) return false;
  }
  return true;
}

Recorder::Recorder(const spec::Spec& spec, const Scenario& sc, const sim::World& world,
                   const std::vector<sim::Obstacle>& obstacles, double duration, long ticks,
                   long log_every, std::string plant)
    : spec_(spec), world_(world), obstacles_(obstacles), log_every_(std::max(1L, log_every)) {
  RunResult& r = r_;
  r.duration = duration;
  r.plant = std::move(plant);
  r.world_name = sc.scene.name.empty() ? sc.scene_path : sc.scene.name;
  r.scene = sc.scene;
  r.scenario_name = sc.name;
  for (const auto& b : spec.behaviours) r.behaviours.push_back(b.name);
  for (const auto& o : spec.observations) r.observations.push_back(o.name);
  scheduled_ = sc.events;
  r.events.reserve(sc.events.size() + 1024);  // room for live events
  r.event_effect.reserve(r.events.capacity());
  r.limits = sc.limits;
  r.scheduled_duration = sc.duration;
  for (const sim::Obstacle& o : obstacles) r.obstacle_names.push_back(o.name);
  for (const spec::Assumption& a : spec.assumptions) r.assumptions.push_back(a.text);
  // Everything Record writes, sized up front.
  const auto periods = static_cast<std::size_t>(ticks / kPlannerTicks + 2);
  r.log.reserve(static_cast<std::size_t>(ticks / log_every_ + 2));
  r.letters.reserve(periods);
  r.letter_times.reserve(periods);
  r.reaches.reserve(1024);
  r.switches.reserve(4096);
  r.pushes.reserve(sc.events.size() + 1024);
  tick_us_.reserve(static_cast<std::size_t>(std::max(0L, ticks)));
  r.timing.longest.reserve(LoopTiming::kListed);
  // Every page of that room written once now, so that the loop takes no first-touch page
  // faults while it fills it.
  Prefault(r.events);
  Prefault(r.event_effect);
  Prefault(r.log);
  Prefault(r.letters);
  Prefault(r.letter_times);
  Prefault(r.reaches);
  Prefault(r.switches);
  Prefault(r.pushes);
  Prefault(tick_us_);
}

void Recorder::Event(sim::WorldEvent e, const char* effect) noexcept {
  Append(std::move(e), effect);
}

void Recorder::Scheduled(std::size_t index, const char* effect) noexcept {
  if (index >= scheduled_.size()) return;
  ++scheduled_applied_;
  Append(std::move(scheduled_[index]), effect);
}

void Recorder::Append(sim::WorldEvent&& e, const char* effect) noexcept {
  RunResult& r = r_;
  if (effect == nullptr && e.kind == sim::WorldEvent::Kind::kPush &&
      r.pushes.size() < r.pushes.capacity())
    r.pushes.push_back({e.t, e.t + e.duration, e.force.norm(), -1});
  if (r.events.size() < r.events.capacity()) {
    r.events.push_back(std::move(e));
    r.event_effect.push_back(effect);
  }
}

void Recorder::RecordTiming(const TickRecord& rec) noexcept {
  LoopTiming& timing = r_.timing;
  const TickTimer::Tick& c = rec.compute;
  if (rec.k == 0) {
    timing.first_us = c.us;  // apart: the distribution is the steady state's
    return;
  }
  if (tick_us_.size() < tick_us_.capacity()) tick_us_.push_back(c.us);
  if (c.us > timing.max_us) {
    timing.max_us = c.us;
    timing.max_at = rec.t;
    timing.max_cause = c.cause;
  }
  if (c.us > kLoopPeriod * 1e6) ++timing.over_period;
  if (!c.slow) return;
  ++timing.slow;
  if (c.cause == TickCause::kPreempted) ++timing.slow_preempted;
  if (c.cause == TickCause::kPageFaults) ++timing.slow_page_faults;
  // The longest kListed, longest first (capacity reserved: no allocation).
  std::vector<LoopTiming::Tick>& v = timing.longest;
  if (v.size() == LoopTiming::kListed && !(c.us > v.back().us)) return;
  if (v.size() == LoopTiming::kListed) v.pop_back();
  const LoopTiming::Tick tick{rec.t, c.us, c.cause};
  v.insert(std::upper_bound(
               v.begin(), v.end(), tick,
               [](const LoopTiming::Tick& a, const LoopTiming::Tick& b) { return a.us > b.us; }),
           tick);
}

// A reach that came no closer for RunLimits::stuck_after while far from its target: the
// barrier nearest the tool is the one that holds it (the CBF's local minimum).
void Recorder::CheckStuck(ReachEpisode& e, double t, const Vec3& x, const Vec3& goal) noexcept {
  // Progress towards where the running leg heads; a new leg (a via point passed) or a
  // target that jumped (another stain seen) starts the count again.
  const double d = (x - goal).norm();
  if ((goal - progress_goal_).norm() > 1e-3) {
    progress_goal_ = goal;
    progress_best_ = d;
    progress_t_ = t;
  }
  if (d < progress_best_ - 1e-3) {
    progress_best_ = d;
    progress_t_ = t;
  }
  const double to_target = (x - e.position).norm();
  if (e.stuck_at >= 0 || e.reached_at >= 0 || to_target <= 2.0 * e.epsilon ||
      t - progress_t_ < r_.limits.stuck_after)
    return;
  e.stuck_at = progress_t_;
  e.stuck_distance = to_target;
  const sim::Scene& sc = r_.scene;
  double best = 1e300;
  int by = ReachEpisode::kWorkspace;
  for (int a = 0; a < 3; ++a) {
    best = std::min({best, x[a] - sc.workspace_min[a], sc.workspace_max[a] - x[a]});
  }
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    const sim::Shape shape = world_.ObstacleShape(static_cast<int>(i));
    if (obstacles_[i].person && shape.center.z() > 50.0) continue;  // not present
    const double c = BarrierClearance(shape, obstacles_[i].margin, x);
    if (c < best) {
      best = c;
      by = static_cast<int>(i);
    }
  }
  e.stuck_clearance = best;
  e.stuck_by = best <= 2.0 * e.epsilon ? by : ReachEpisode::kNoBarrier;  // resting on it
}

void Recorder::Record(const TickRecord& rec) noexcept {
  RunResult& r = r_;
  const double t = rec.t;
  RecordTiming(rec);
  // The planner's period: the run's word, deadlocks and rejections.
  if (rec.planned) {
    const task::Decision& d = rec.decision;
    if (d.status == task::PlanStatus::kDeadlock) ++r.deadlock_ticks;
    if (d.status == task::PlanStatus::kRejected) ++r.rejected_ticks;
    if (d.stepped && r.letters.size() < r.letters.capacity()) {
      r.letters.emplace_back(d.letter_sigma_u, d.letter_behaviour);
      r.letter_times.push_back(t);
    }
  }
  // The reach episodes.
  if (rec.reach_interrupted && last_reach_recorded_ && !r.reaches.empty())
    r.reaches.back().interrupted = true;
  if (rec.switched && !r.reaches.empty() && r.reaches.back().ended_at < 0)
    r.reaches.back().ended_at = t;
  r.switch_count += rec.switched;
  if (rec.switched && r.switches.size() < r.switches.capacity())
    r.switches.emplace_back(t, rec.behaviour);
  if (rec.reach_chosen_again && last_reach_recorded_ && !r.reaches.empty())
    ++r.reaches.back().repeats;
  if (rec.reach_started) {
    last_reach_recorded_ = r.reaches.size() < r.reaches.capacity();
    if (last_reach_recorded_) {
      ReachEpisode e;
      e.behaviour = rec.behaviour;
      if (rec.reach_target != nullptr) e.target = *rec.reach_target;  // short names: SSO
      e.position = rec.reach_position;
      e.start = t;
      e.epsilon = rec.reach_epsilon;
      e.angle_tolerance = rec.reach_angle_tolerance;
      e.deadline = rec.reach_deadline;
      e.min_distance = (rec.x - rec.reach_position).norm();
      progress_goal_ = rec.reach_goal;
      progress_best_ = (rec.x - rec.reach_goal).norm();
      progress_t_ = t;
      r.reaches.push_back(std::move(e));
    }
  }
  if (rec.reach_tracked && last_reach_recorded_ && !r.reaches.empty()) {
    ReachEpisode& e = r.reaches.back();
    e.position = rec.reach_position;
    e.min_distance = std::min(e.min_distance, (rec.x_after - e.position).norm());
    if (e.angle_tolerance > 0) e.min_angle = std::min(e.min_angle, rec.out.orientation_error);
    CheckStuck(e, t, rec.x_after, rec.reach_goal);
  }
  if (last_reach_recorded_ && !r.reaches.empty() && r.reaches.back().reached_at < 0 &&
      rec.reach_reached_at >= 0 && rec.behaviour == r.reaches.back().behaviour)
    r.reaches.back().reached_at = rec.reach_reached_at;
  // Safety: the barriers, and the clearance from each present person's body. A violation
  // that begins while a push acts, or just after, is the push's to its end.
  const double b = rec.out.barrier;
  r.min_barrier = std::min(r.min_barrier, b);
  if (b < 0) {
    if (violation_push_ == -2) {
      violation_push_ = -1;
      for (std::size_t i = r.pushes.size(); i-- > 0;) {
        const PushRecovery& p = r.pushes[i];
        if (t >= p.start - 1e-12 && t <= p.end + RunLimits::kPushAftermath) {
          violation_push_ = static_cast<int>(i);
          break;
        }
      }
    }
  } else {
    violation_push_ = -2;
  }
  if (violation_push_ >= 0) {
    if (!r.pushed_violation || b < r.pushed_violation->barrier)
      r.pushed_violation = PushedViolation{b, t, violation_push_};
  } else {
    r.min_barrier_controller = std::min(r.min_barrier_controller, b);
  }
  if (rec.relaxed) ++r.qp_relaxed;
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    if (!obstacles_[i].person) continue;
    const sim::Shape shape = world_.ObstacleShape(static_cast<int>(i));
    if (shape.center.z() > 50.0) continue;  // not present
    const double d = sim::SolidDistance(shape, rec.x_after);
    r.min_person_distance = std::min(r.min_person_distance, d);
    r.min_person_clearance = std::min(r.min_person_clearance, d - obstacles_[i].margin);
  }
  // Recovery from pushes: back within 1 cm of a nominal motion's reference.
  const bool nominal =
      rec.behaviour >= 0 && !spec_.behaviours[static_cast<std::size_t>(rec.behaviour)].durative();
  for (PushRecovery& p : r.pushes) {
    if (t >= p.end && nominal) p.judged = true;
    if (p.recovered_at < 0 && t >= p.end && nominal && std::sqrt(rec.out.lyapunov) < 0.01)
      p.recovered_at = t;
  }
  // The log.
  if (rec.k % log_every_ == 0 && r.log.size() < r.log.capacity()) {
    LogRecord row;
    row.t = t;
    row.q = rec.q;
    row.x = rec.x;
    row.x_ref_dot = rec.v;
    row.target = rec.out.target;
    row.behaviour = rec.behaviour;
    if (rec.last_decision != nullptr) {
      row.state = rec.last_decision->state;
      row.state_set = rec.last_decision->num_states_in_set;
      row.plan_status = static_cast<std::uint8_t>(rec.last_decision->status);
    }
    row.sigma_u = rec.sigma_u;
    row.barrier = rec.out.barrier;
    row.stl_barrier = rec.out.stl_barrier;
    row.lyapunov = rec.out.lyapunov;
    row.orientation_error = rec.out.orientation_error;
    row.eta = rec.out.eta;
    row.contact_force = rec.contact_force;
    row.qp_status = static_cast<std::uint8_t>(rec.out.qp_status);
    row.blending = rec.out.blending;
    r.log.push_back(row);
  }
}

RunResult Recorder::Finish(long ticks, double wall_seconds, const task::Planner& planner,
                           const task::Assumptions& assumptions, std::uint64_t qp_infeasible,
                           std::uint64_t watchdog_trips, const sim::World& world,
                           const ThreadUsage& usage) {
  RunResult& r = r_;
  r.duration = static_cast<double>(ticks) * kLoopPeriod;
  r.wall_seconds = wall_seconds;
  // The scenario's events the run never applied (it ended, or was ended, before them).
  r.events_not_reached = static_cast<int>(scheduled_.size() - scheduled_applied_);
  // A reach neither met nor past its deadline when the run ended is unfinished.
  for (ReachEpisode& e : r.reaches) {
    if (!e.interrupted && e.reached_at < 0 && e.start + e.deadline > r.duration)
      e.unfinished = true;
    if (e.ended_at < 0) e.ended_at = r.duration;
  }
  r.qp_infeasible = qp_infeasible;
  r.watchdog_trips = watchdog_trips;
  r.world = world.stats();
  // Loop timing.
  std::sort(tick_us_.begin(), tick_us_.end());
  if (!tick_us_.empty()) {
    r.timing.p50_us = tick_us_[tick_us_.size() / 2];
    r.timing.p99_us = tick_us_[std::min(tick_us_.size() - 1, tick_us_.size() * 99 / 100)];
  }
  r.timing.involuntary_switches = usage.involuntary_switches;
  r.timing.page_faults = usage.page_faults;
  // The spec on the run's word and the planner's continuation from where it ended.
  r.word = task::JudgeWord(planner, r.letters, planner.state());
  if (r.word.violated) {
    r.violated_at = r.word.violated_at < r.letter_times.size() ? r.letter_times[r.word.violated_at]
                                                               : r.duration;
  }
  // The environment assumptions on the same word; the running period's observations
  // follow the last letter.
  for (std::size_t i = 0; i < r.letters.size() && !assumptions.empty(); ++i) {
    const task::Valuation next =
        i + 1 < r.letters.size() ? r.letters[i + 1].first : planner.state().sigma_u;
    std::size_t broken = 0;
    if (!assumptions.Allows(i, r.letters[i].first, r.letters[i].second, next, &broken)) {
      r.assumption_broken_at = r.letter_times[i];
      r.assumption_broken = assumptions.text(broken);
      break;
    }
  }
  // The running period's observations, which no letter holds yet, against the invariants.
  if (r.assumption_broken_at < 0 && !assumptions.empty() && planner.state().started &&
      !assumptions.Possible(planner.state().sigma_u)) {
    r.assumption_broken_at = r.duration;
    r.assumption_broken = "an invariant, by the observations at the end of the run";
  }
  r.goals = world.Goals();
  r.switching = JudgeSwitching(r, spec_);
  return std::move(r);
}

}  // namespace rtlplan::runtime
