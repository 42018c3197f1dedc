#pragma once
/// @file
/// The closed loop's bookkeeping, apart from the loop: a `Recorder` is fed one plain
/// `TickRecord` per 1 kHz tick (and each live event the loop applied) and owns
/// everything a run is judged by: the run's word, the reach episodes with their
/// closest approach and time met, the pushes and when the tool recovered from each,
/// the switches, the smallest barrier value and the tool's clearance from people,
/// the log rows, the controller's time per tick (its distribution, the ticks over the period, the
/// longest with their cause). `Finish` adds what only the end knows
/// (the spec on the run's word and its continuation, the environment assumptions,
/// the world's goals) and returns the `RunResult`, whose `Verdicts()` and
/// `all_hold()` are the one verdict list the summary, the report, the dashboard and
/// `rtlplan run`'s exit status read.
///
/// The loop (`Session::Tick`, runner.h) keeps only what steers it: the commands and
/// events, the planner, the motion step, the output stage, the plant and the world,
/// and the running reach as far as the planner must know it (met, or past t*).
///
/// `Event` and `Record` are real-time safe: every container is sized when the
/// recorder is made (a run's log rows, letters and tick times from its length; up
/// to 1,024 reaches and 4,096 switches, and room for 1,024 live events and pushes
/// beyond the scenario's; what does not fit is dropped, not allocated).
///
/// Blame: a barrier violation (B(x) < 0) that begins while a push acts on the tool or
/// within RunLimits::kPushAftermath after it is that push's doing to its end; it is kept
/// apart from the controller's own (`RunResult::pushed_violation`).
#include <cstdint>
#include <string>
#include <vector>

#include "rtlplan/motion/motion_planner.h"
#include "rtlplan/runtime/runner.h"
#include "rtlplan/sim/world.h"
#include "rtlplan/spec/spec.h"
#include "rtlplan/task/analysis.h"
#include "rtlplan/task/planner.h"

namespace rtlplan::runtime {

inline constexpr double kLoopPeriod = 1e-3;  ///< s: the motion step, output stage and plant
inline constexpr int kPlannerTicks = 5;      ///< loop ticks per planner tick (200 Hz)

/// What one tick did, as the loop saw it.
struct TickRecord {
  long k = 0;                                   ///< the tick's index from 0
  double t = 0;                                 ///< the tick's start, s
  control::Joint7 q = control::Joint7::Zero();  ///< joints at the start
  Vec3 x = Vec3::Zero();                        ///< tool at the start, m
  Vec3 x_after = Vec3::Zero();                  ///< tool after the plant's step, m
  Vec3 v = Vec3::Zero();                        ///< the shaped command sent to the plant, m/s
  Vec3 w = Vec3::Zero();                        ///< its angular part, rad/s (base frame)
  double contact_force = 0;                     ///< after the step, N
  int behaviour = -1;                           ///< after this tick's decision; -1 hold
  std::uint64_t sigma_u = 0;                    ///< the observations the planner last read
  // The 200 Hz planner, when it ran this tick.
  bool planned = false;
  task::Decision decision;  ///< its decision (valid when planned)
  bool switched = false;    ///< the behaviour changed
  // The running reach.
  bool reach_interrupted = false;                ///< a switch ended it before it was met or missed
  bool reach_started = false;                    ///< a new reach instance began (fields below)
  bool reach_chosen_again = false;               ///< chosen again while already within its ε
  const std::string* reach_target = nullptr;     ///< its target's name (started)
  double reach_epsilon = 0, reach_deadline = 0;  ///< m, s (started)
  double reach_angle_tolerance = 0;              ///< rad (started; 0: position only)
  bool reach_tracked = false;          ///< it runs, neither met nor past t*, after this tick
  Vec3 reach_position = Vec3::Zero();  ///< its target now, m
  Vec3 reach_goal = Vec3::Zero();  ///< where its running leg heads: a via point or the target, m
  double reach_reached_at = -1;    ///< when the loop saw it within ε, s (-1: not yet)
  // The motion step.
  motion::MotionOutput out;
  bool relaxed = false;                           ///< the CLF was relaxed
  const task::Decision* last_decision = nullptr;  ///< the planner's latest, for the log
  TickTimer::Tick compute;  ///< planner + motion + output stage: µs, and a slow tick's cause
};

/// How far `x` is on the allowed side of the barrier the motion planner keeps around an
/// obstacle of shape `s` with `margin` (runner.cc): above the plane of a box's, patch's
/// or plane's top (a plane along its normal), outside a sphere, outside a cylinder's or
/// capsule's capsule; negative inside, m. Allocates: no.  Throws: no.
double BarrierClearance(const sim::Shape& s, double margin, const Vec3& x) noexcept;

class Recorder {
 public:
  /// For a run of `ticks` ticks logging every `log_every`; `world` and `obstacles`
  /// (the world's, in its order) give the people the tool keeps clear of.
  Recorder(const spec::Spec& spec, const Scenario& scenario, const sim::World& world,
           const std::vector<sim::Obstacle>& obstacles, double duration, long ticks, long log_every,
           std::string plant);

  /// An event the loop applied (its time set), and the world's word on it: nullptr when
  /// it took effect, else why it changed nothing. Real-time safe when `e` is moved in.
  void Event(sim::WorldEvent e, const char* effect) noexcept;
  /// The scenario's event `index` (in Scenario::events), applied: as Event, from the
  /// recorder's own copy (moved, so that long names allocate nothing in the loop).
  void Scheduled(std::size_t index, const char* effect) noexcept;
  /// One tick. Real-time safe.
  void Record(const TickRecord& r) noexcept;

  /// What the run has recorded so far.
  const RunResult& result() const noexcept { return r_; }

  /// The end of the run after `ticks` ticks: the judgement of the run's word by the
  /// planner's continuation, the assumptions, the counters only the loop's parts
  /// keep, the world's goals and stats, timings. Leaves the recorder spent.
  RunResult Finish(long ticks, double wall_seconds, const task::Planner& planner,
                   const task::Assumptions& assumptions, std::uint64_t qp_infeasible,
                   std::uint64_t watchdog_trips, const sim::World& world,
                   const ThreadUsage& usage = {});

 private:
  const spec::Spec& spec_;
  const sim::World& world_;
  const std::vector<sim::Obstacle>& obstacles_;
  long log_every_ = 10;
  bool last_reach_recorded_ = false;           // the running reach has an episode in r_.reaches
  double progress_best_ = 0, progress_t_ = 0;  // the running reach: closest by 1 mm, since when
  void CheckStuck(ReachEpisode& e, double t, const Vec3& x, const Vec3& goal) noexcept;
  int violation_push_ = -2;  // the barrier violation now: -2 none, -1 the controller's, else a push
  void RecordTiming(const TickRecord& r) noexcept;
  std::vector<float> tick_us_;
  std::vector<sim::WorldEvent> scheduled_;  // the scenario's events, moved out as applied
  std::size_t scheduled_applied_ = 0;
  Vec3 progress_goal_ = Vec3::Zero();  // where the running reach's leg heads
  void Append(sim::WorldEvent&& e, const char* effect) noexcept;
  RunResult r_;
};

}  // namespace rtlplan::runtime
