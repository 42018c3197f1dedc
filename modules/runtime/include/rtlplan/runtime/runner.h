#pragma once
/// @file
/// The closed loop of the paper's Fig. 2, deterministic and multi-rate: the plant
/// and the motion planner at 1 kHz, the task planner at 200 Hz.
///
/// Each 1 ms tick: scripted events due are applied to the world; every fifth tick
/// the task planner reads the observations σu from the world and picks a behaviour
/// (a switch starts a nominal motion, a reach task towards a world target, or the
/// hold); the motion planner turns it into ẋ_ref; the output stage shapes it within
/// the arm's limits; the plant moves; the world sees the result (contact, coverage,
/// drops). A reach behaviour is complete when the motion planner reports it
/// reached (the world is told: a gripper closes, a timer restarts, a person is served)
/// or its deadline t* passed.
///
/// Everything the loop touches is allocated before it starts, so ticks allocate
/// nothing. The same loop serves `rtlplan run` and, stepped tick by tick, the
/// dashboard.
///
/// Allocates: in Create and before the loop.  Throws: no (setup problems are diagnostics).
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "rtlplan/core/result.h"
#include "rtlplan/runtime/scenario.h"
#include "rtlplan/runtime/tick_timer.h"
#include "rtlplan/sim/plant.h"
#include "rtlplan/sim/world.h"
#include "rtlplan/spec/spec.h"
#include "rtlplan/task/analysis.h"
#include "rtlplan/task/planner.h"

namespace rtlplan::runtime {

/// One row of the log (every `log_every` s).
struct LogRecord {
  double t = 0;
  control::Joint7 q = control::Joint7::Zero();
  Vec3 x = Vec3::Zero(), x_ref_dot = Vec3::Zero(), target = Vec3::Zero();
  int behaviour = -1;           ///< index into the spec's behaviours; -1 hold
  std::uint32_t state = 0;      ///< committed automaton state
  std::uint32_t state_set = 0;  ///< size of the consistent state set
  std::uint64_t sigma_u = 0;    ///< observations, bit i = the spec's observation i
  double barrier = 0, stl_barrier = 0, lyapunov = 0, eta = 0;
  double orientation_error = 0;  ///< ‖e_R‖ of the motion step, rad
  double contact_force = 0;      ///< N
  std::uint8_t plan_status = 0, qp_status = 0;
  bool blending = false;
};

/// One reach behaviour instance (planner.h) from its start: judged by its own ε and
/// t* — met when the tool came within ε of the target by start + t*, whatever
/// observation changed meanwhile. Only a switch to another behaviour before that
/// interrupts it; a run that ends first leaves it unfinished. Neither is judged.
struct ReachEpisode {
  int behaviour = -1;
  std::string target;
  Vec3 position = Vec3::Zero();    ///< the target's position, m
  double start = 0, deadline = 0;  ///< s; t* from the start
  double epsilon = 0;
  double angle_tolerance = 0;   ///< rad: also within this of its orientation (0: position only)
  double reached_at = -1;       ///< s, -1 if not reached
  double ended_at = -1;         ///< s: the switch away from it, or the end of the run
  double min_angle = 1e300;     ///< rad, smallest orientation error (with an orientation)
  double min_distance = 1e300;  ///< m, closest approach
  bool interrupted = false;     ///< the planner switched behaviour before it was met or missed
  bool unfinished = false;      ///< the run ended before it was met and before its deadline
  int repeats = 0;  ///< times the planner chose it again, already met, while the world caught up
  /// Stuck: from `stuck_at` it came no closer (by 1 mm) to where its leg heads for
  /// RunLimits::stuck_after while farther than 2 ε from the target, `stuck_distance` from
  /// it; `stuck_by` the barrier nearest the tool then, `stuck_clearance` m from it: an
  /// index into RunResult::obstacle_names, kWorkspace, or kNoBarrier (none within 2 ε).
  double stuck_at = -1;
  double stuck_distance = 0, stuck_clearance = 0;
  int stuck_by = -1;
  static constexpr int kWorkspace = -1, kNoBarrier = -2;
  bool judged() const noexcept { return !interrupted && !unfinished; }
  bool met() const noexcept { return reached_at >= 0 && reached_at <= start + deadline + 1e-9; }
};

/// A push on the tool, judged by a nominal motion after it: recovered when back within 1 cm
/// of the motion's reference. A push after which no nominal motion ran (the task went on
/// with reaches, which their own deadlines judge, or the run ended) is not judged.
struct PushRecovery {
  double start = 0, end = 0;  ///< s
  double force = 0;           ///< N, magnitude
  double recovered_at = -1;   ///< back within 1 cm of the reference, s (-1: not, or no motion)
  bool judged = false;        ///< a nominal motion ran after it ended
};

/// How the robot switched behaviours over a run (the "switching" verdict): every
/// change of behaviour after the first choice, the most in any 1 s window, and the
/// shortest stay in a behaviour the robot switched straight back from (A, B, A) where
/// B did not end by its own completion and no event explains it (the world took one in
/// the stay or the second before: the planner followed the world, it did not chatter).
struct Switching {
  int count = 0;
  int most_in_a_second = 0;
  double most_at = 0;                   ///< s, where that window starts
  std::optional<double> shortest_back;  ///< s (none: it never switched straight back)
  double shortest_back_at = 0;          ///< s, when that stay began
  int shortest_back_behaviour = -1;     ///< the behaviour of that stay
};

/// The deepest barrier violation a push drove (RunLimits::judge_pushed).
struct PushedViolation {
  double barrier = 0;  ///< the smallest B(x) in it
  double t = 0;        ///< s, when
  int push = -1;       ///< index into RunResult::pushes
};

/// One verdict on a run: what is judged, whether it holds, and the figures.
struct Verdict {
  std::string name;  ///< e.g. "spec", "STL deadlines", "stains removed"
  bool holds = true;
  std::string detail;  ///< e.g. "3 of 3 met, smallest margin 1.20 s"
  /// The figure behind it, negative when it fails (docs/sweeps.md §3 gives each one): the
  /// smallest deadline margin (s), B(x), clearance from people (m), switch-rate headroom
  /// (1/s), or minus the count of bad ticks, QPs, trips, goals or pushes. None for the
  /// spec and the assumptions (true or false) and when nothing was judged.
  std::optional<double> margin;
  const char* unit = "";  ///< "s", "m", "1/s", "" (a count)
};

/// The controller's time per 1 ms tick (the task planner, the motion step and the output
/// stage; tick_timer.h): its distribution, the ticks over the period and the longest
/// ones with their cause.
struct LoopTiming {
  /// A tick of the loop: when, how long, and why (for slow ticks, kSlowTickUs).
  struct Tick {
    double t = 0;  ///< s
    float us = 0;  ///< µs
    TickCause cause = TickCause::kController;
  };
  static constexpr std::size_t kListed = 16;     ///< slow ticks kept, the longest
  double p50_us = 0, p99_us = 0, max_us = 0;     ///< over every tick after the first
  double max_at = 0;                             ///< s, when the longest tick was
  TickCause max_cause = TickCause::kController;  ///< its cause, when slow
  double first_us = 0;                           ///< the first tick's (after the warm-up)
  int over_period = 0;        ///< ticks longer than the 1 ms period: deadlines a real loop misses
  int slow = 0;               ///< ticks longer than kSlowTickUs
  int slow_preempted = 0;     ///< of those, the ones the OS preempted
  int slow_page_faults = 0;   ///< of those, the ones with page faults
  std::vector<Tick> longest;  ///< the slow ticks, longest first (at most kListed)
  std::int64_t involuntary_switches = 0;  ///< of the loop's thread over the run
  std::int64_t page_faults = 0;           ///< of the loop's thread over the run (after warm-up)
  /// One sentence on the longest tick: within 10x the median, or why not.
  std::string Explain() const;
};

struct RunOptions {
  double log_every = 0.01;  ///< s between log rows
  double duration = 0;      ///< override the scenario's (0: keep)
  /// Called with true just before the first tick and with false just after the last
  /// (instrumentation: the allocation test counts what happens in between).
  std::function<void(bool)> loop_hook;
};

/// A robot on the wire (the bridge, bridge/bridge.h), judged as the verdict "robot state":
/// after each command, the robot's next state must come within the timeout.
struct RobotLink {
  std::string topic;       ///< where the state comes from, e.g. "rt/…/current_pose"
  double timeout = 0;      ///< s
  double longest_gap = 0;  ///< s of wall time, the longest wait from a command to the next state
  double longest_at = 0;   ///< s of the run, when that wait ended
  bool lost = false;       ///< a gap reached the timeout: the run ended there
  double lost_at = 0;      ///< s of the run
  std::string lost_why;    ///< what went: no state, a stamp that stayed, no command reader
  /// The robot's time over the run (its stamps) and the loop's (1 ms a state): they part when
  /// states are skipped or the robot runs at another rate. Apart by more than `timeout`, the
  /// run's deadlines were judged on a clock not the robot's, and the verdict fails.
  double robot_time = 0, loop_time = 0;
};

struct RunResult {
  std::vector<LogRecord> log;
  std::vector<ReachEpisode> reaches;
  std::vector<PushRecovery> pushes;
  std::vector<std::pair<double, int>> switches;  ///< (t, behaviour) at every change
  /// The run's word (planner.h): one letter (σu, behaviour) per period, with the time
  /// the period ended.
  std::vector<std::pair<std::uint64_t, int>> letters;
  std::vector<double> letter_times;
  std::vector<std::string> behaviours, observations;  ///< the spec's names
  /// The events applied, in order (scripted, random and live); an event that changed
  /// nothing has the world's reason in `event_effect` (nullptr: it took effect).
  std::vector<sim::WorldEvent> events;
  std::vector<const char*> event_effect;
  /// The scenario's events the run did not reach (it was cut short: `duration` below
  /// the scenario's `scheduled_duration`).
  int events_not_reached = 0;
  std::vector<std::string> obstacle_names;  ///< the world's obstacles, in its order
  int switch_count = 0;           ///< every change of behaviour (`switches` keeps the first 4,096)
  double scheduled_duration = 0;  ///< s, the scenario's
  RunLimits limits;               ///< the scenario's
  Switching switching;
  task::WordVerdict word;   ///< the spec on the run's word and its planned continuation
  double violated_at = -1;  ///< s, when a prefix violated the spec
  std::vector<std::string> assumptions;  ///< the spec's environment assumptions
  double assumption_broken_at = -1;      ///< s, -1 if every assumption held
  std::string assumption_broken;         ///< the one that broke first
  double min_barrier = 1e300;            ///< smallest safety B(x) over the run
  /// smallest B(x) outside violations a push drove (the controller's own doing)
  double min_barrier_controller = 1e300;
  std::optional<PushedViolation> pushed_violation;  ///< the deepest a push drove
  double min_person_distance = 1e300;   ///< m, tool to the nearest present person's body
  double min_person_clearance = 1e300;  ///< m, that distance less the body's margin (worst)
  sim::Scene scene;                     ///< the world's description
  int deadlock_ticks = 0, rejected_ticks = 0;
  std::uint64_t qp_infeasible = 0, qp_relaxed = 0, watchdog_trips = 0;
  sim::WorldStats world;
  std::vector<sim::WorldGoal> goals;  ///< what the world counts as done, and of how many
  double duration = 0, wall_seconds = 0;
  LoopTiming timing;  ///< controller compute per 1 ms tick
  std::string plant, world_name, scenario_name;
  std::optional<RobotLink> robot;  ///< set by the bridge; none for rtlplan's own plants

  bool deadlines_met() const noexcept;
  int reaches_met() const noexcept;
  int reaches_judged() const noexcept;
  int pushes_recovered() const noexcept;
  int pushes_judged() const noexcept;
  bool satisfied() const noexcept { return word.satisfied(); }
  /// Every verdict on the run, in the order reports print them (one place: the CLI's
  /// exit status, the summary, the report and the tests read this list).
  std::vector<Verdict> Verdicts() const;
  /// Whether every verdict holds.
  bool all_hold() const;
};

/// A command from outside the loop (the dashboard): a world event, applied at the
/// start of the next tick with that tick's time, or an override of one of the
/// spec's observations (value 1 or 0; −1 gives it back to the world).
struct LiveCommand {
  enum class Kind { kEvent, kOverride };
  Kind kind = Kind::kEvent;
  sim::WorldEvent event;
  int observation = -1;
  int value = -1;
};

/// One safety barrier as the motion planner keeps it now, widened by its obstacle's
/// margin: the volume the tool stays out of. A half-space keeps n·x >= d (`a` = n,
/// `radius` = d); a sphere keeps out of the ball of `radius` around `a`; a capsule out of
/// the points within `radius` of the segment a–b. An absent person's lies far away.
struct BarrierVolume {
  enum class Kind : std::uint8_t { kHalfSpace, kSphere, kCapsule };
  Kind kind = Kind::kHalfSpace;
  Vec3 a = Vec3::Zero(), b = Vec3::Zero();  ///< m (a half-space's `a`: its unit normal)
  double radius = 0;                        ///< m (a half-space's offset d)
  char name[24] = {};                       ///< the obstacle's name (a person's: "who/body")
  bool person = false;                      ///< a person's body
};

/// What a watcher sees at one instant (plain data, copied out of the loop).
struct Snapshot {
  double t = 0;
  control::Joint7 q = control::Joint7::Zero();
  Vec3 x = Vec3::Zero(), x_ref_dot = Vec3::Zero(), target = Vec3::Zero();
  int behaviour = -1;
  std::uint32_t state = 0, next_state = 0, distance = 0, state_set = 0;
  int plan_status = 0;
  std::uint64_t sigma_u = 0, override_mask = 0;
  double barrier = 0, stl_barrier = 0, lyapunov = 0, eta = 0, speed = 0, contact_force = 0;
  double person_distance = 1e300;  ///< m, tool to the nearest present person's body (1e300: none)
  /// The scene's bodies, stains, holdables and people's bodies (room for any scene).
  std::array<sim::WorldVisual, sim::kMaxVisuals> visual{};
  int visuals = 0;
  /// The tool's orientation (base frame), and the controller's Cartesian force at the
  /// tool, N (sim::PlantState::command_force).
  Mat3 rotation = Mat3::Identity();
  Vec3 command_force = Vec3::Zero();
  /// The safety barriers, one per obstacle (at most motion::kMaxBarriers).
  std::array<BarrierVolume, 8> barrier_volume{};
  int barrier_volumes = 0;
};

class Runner;
struct RunnerImpl;

/// One episode, ticked by its owner one millisecond at a time (`Runner::Run` ticks
/// it to the end; the dashboard paces it to real time). `Tick` is real-time safe;
/// `Push` may be called from any thread.
class Session {
 public:
  ~Session();
  void Tick() noexcept;
  bool finished() const noexcept;
  double time() const noexcept;
  /// Queues a command for the next tick; false when the queue is full.
  bool Push(const LiveCommand& command);
  /// The current state, for watchers (call from the ticking thread).
  Snapshot Look() const noexcept;
  /// σu as the planner sees it now (the world's, with the overrides).
  std::uint64_t Observations() const noexcept;
  const RunResult& result() const noexcept;
  /// The planner, as the loop last left it: its run state (the consistent state
  /// set) and `Explain` (call from the ticking thread, between ticks).
  const task::Planner& planner() const noexcept;
  /// Post-processing (trace monitor, timings) of what ran so far.
  RunResult Finish();

 private:
  friend class Runner;
  struct State;
  Session(RunnerImpl& impl, const RunOptions& options);
  std::unique_ptr<State> state_;
};

/// Makes the plant a runner drives, for its world (the scenario's `plant:` when none is
/// given): the bridge's plant is a robot on the wire (bridge/bridge.h).
using PlantFactory = std::function<std::unique_ptr<sim::Plant>(const sim::World& world)>;

class Runner {
 public:
  /// Loads the spec, the motion models, the world and the plant of the scenario (or the
  /// one `make_plant` makes).
  static Result<std::unique_ptr<Runner>> Create(const Scenario& scenario,
                                                const PlantFactory& make_plant = {});
  ~Runner();

  /// Runs the whole episode.
  RunResult Run(const RunOptions& options = {});
  /// An episode to tick by hand (one at a time per runner).
  std::unique_ptr<Session> Start(const RunOptions& options = {});

  const spec::Spec& spec() const noexcept;
  const Scenario& scenario() const noexcept;
  const task::PlannerConfig& planner_config() const noexcept;

 private:
  using Impl = RunnerImpl;
  explicit Runner(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace rtlplan::runtime
