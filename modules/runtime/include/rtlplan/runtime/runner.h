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
/// reached (the world is told: the gripper closes, the towel dips) or its deadline
/// t* passed.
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
#include <string>
#include <vector>

#include "rtlplan/core/result.h"
#include "rtlplan/runtime/scenario.h"
#include "rtlplan/sim/world.h"
#include "rtlplan/spec/spec.h"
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
  double contact_force = 0;  ///< N
  std::uint8_t plan_status = 0, qp_status = 0;
  bool blending = false;
};

/// One reach behaviour from its start to completion (or interruption).
struct ReachEpisode {
  int behaviour = -1;
  std::string target;
  Vec3 position = Vec3::Zero();    ///< the target's position, m
  double start = 0, deadline = 0;  ///< s; t* from the start
  double epsilon = 0;
  double reached_at = -1;       ///< s, -1 if not reached
  double min_distance = 1e300;  ///< m, closest approach
  bool interrupted = false;     ///< σu changed before it completed, or the run ended first
};

struct PushRecovery {
  double start = 0, end = 0;  ///< s
  double force = 0;           ///< N, magnitude
  double recovered_at = -1;   ///< back within 1 cm of the reference, s (-1: not, or no motion)
};

struct RunOptions {
  double log_every = 0.01;  ///< s between log rows
  double duration = 0;      ///< override the scenario's (0: keep)
  /// Called with true just before the first tick and with false just after the last
  /// (instrumentation: the allocation test counts what happens in between).
  std::function<void(bool)> loop_hook;
};

struct RunResult {
  std::vector<LogRecord> log;
  std::vector<ReachEpisode> reaches;
  std::vector<PushRecovery> pushes;
  std::vector<std::pair<double, int>> switches;       ///< (t, behaviour) at every change
  std::vector<std::uint64_t> letter_sigma;            ///< per planner tick
  std::vector<int> letter_behaviour;                  ///< per planner tick
  std::vector<std::string> behaviours, observations;  ///< the spec's names
  std::vector<sim::WorldEvent> events;
  bool trace_violated = false;        ///< the trace monitor's state set emptied
  bool final_lasso_accepted = false;  ///< the last letter repeated forever satisfies the spec
  double min_barrier = 1e300;         ///< smallest safety B(x) over the run
  int deadlock_ticks = 0, rejected_ticks = 0;
  std::uint64_t qp_infeasible = 0, qp_relaxed = 0, watchdog_trips = 0;
  sim::WorldStats world;
  double duration = 0, wall_seconds = 0;
  double tick_p50_us = 0, tick_p99_us = 0, tick_max_us = 0;  ///< controller compute per 1 ms tick
  std::string plant, world_name, scenario_name;

  bool deadlines_met() const noexcept;
  int reaches_met() const noexcept;
  bool satisfied() const noexcept { return !trace_violated && final_lasso_accepted; }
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
  std::array<sim::WorldVisual, 32> visual{};  ///< stains, eraser, bowl, person, ...
  int visuals = 0;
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
  /// Post-processing (trace monitor, timings) of what ran so far.
  RunResult Finish();

 private:
  friend class Runner;
  struct State;
  Session(RunnerImpl& impl, const RunOptions& options);
  std::unique_ptr<State> state_;
};

class Runner {
 public:
  /// Loads the spec, the motion models, the world and the plant of the scenario.
  static Result<std::unique_ptr<Runner>> Create(const Scenario& scenario);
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
