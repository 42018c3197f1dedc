#include "rtlplan/runtime/runner.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <mutex>

#include "rtlplan/control/controller.h"
#include "rtlplan/ds/motion_model.h"
#include "rtlplan/motion/motion_planner.h"
#include "rtlplan/sim/kinematic_sim.h"
#include "rtlplan/sim/mujoco_sim.h"
#include "rtlplan/sim/scene_world.h"
#include "rtlplan/spec/spec.h"
#include "rtlplan/task/analysis.h"
#include "rtlplan/task/planner.h"

namespace rtlplan::runtime {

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

namespace {

std::string Fixed(double v, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, v);
  return buffer;
}

}  // namespace

std::vector<Verdict> RunResult::Verdicts() const {
  std::vector<Verdict> out;
  // The spec, on the run's word and its planned continuation.
  {
    Verdict v{"spec", word.satisfied(), ""};
    const std::string n = std::to_string(letters.size());
    if (word.violated) {
      v.detail = "violated: letter " + std::to_string(word.violated_at + 1) + " of the run (t = " +
                 Fixed(violated_at, 3) + " s) leaves every automaton state";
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
    Verdict v{"environment assumptions", assumption_broken_at < 0, ""};
    v.detail = v.holds ? "all " + std::to_string(assumptions.size()) + " held"
                       : "broken at t = " + Fixed(assumption_broken_at, 3) +
                             " s: " + assumption_broken + " (the planner's guarantees assume it)";
    out.push_back(std::move(v));
  }
  {
    int interrupted = 0, unfinished = 0;
    double margin = 1e300;
    for (const ReachEpisode& e : reaches) {
      interrupted += e.interrupted;
      unfinished += e.unfinished;
      if (e.judged() && e.met()) margin = std::min(margin, e.start + e.deadline - e.reached_at);
    }
    Verdict v{"STL deadlines", deadlines_met(), ""};
    v.detail = std::to_string(reaches_met()) + " of " + std::to_string(reaches_judged()) + " met";
    if (margin < 1e299) v.detail += ", smallest margin " + Fixed(margin, 2) + " s";
    if (interrupted > 0) v.detail += "; " + std::to_string(interrupted) + " ended by a switch";
    if (unfinished > 0) v.detail += "; " + std::to_string(unfinished) + " unfinished at the end";
    out.push_back(std::move(v));
  }
  out.push_back({"safety barriers", min_barrier >= -1e-6,
                 min_barrier < 1e299 ? "smallest B(x) = " + Fixed(min_barrier, 4) : "none"});
  if (min_person_distance < 1e299) {
    out.push_back({"distance to people", min_person_clearance >= -1e-6,
                   "smallest " + Fixed(min_person_distance, 3) + " m, " +
                       Fixed(min_person_clearance, 3) + " m beyond the margin"});
  }
  out.push_back({"planner", deadlock_ticks == 0 && rejected_ticks == 0,
                 std::to_string(deadlock_ticks) + " deadlock ticks, " +
                     std::to_string(rejected_ticks) + " rejected ticks"});
  out.push_back({"motion QPs", qp_infeasible == 0,
                 std::to_string(qp_infeasible) + " infeasible, " + std::to_string(qp_relaxed) +
                     " with the CLF relaxed"});
  out.push_back({"output stage", watchdog_trips == 0,
                 std::to_string(watchdog_trips) + " watchdog trips"});
  for (const sim::WorldGoal& g : goals) {
    out.push_back({g.what, g.achieved == g.total,
                   std::to_string(g.achieved) + " of " + std::to_string(g.total)});
  }
  out.push_back({"pushes recovered", pushes_recovered() == static_cast<int>(pushes.size()),
                 std::to_string(pushes_recovered()) + " of " + std::to_string(pushes.size()) +
                     " (back within 1 cm of a nominal motion)"});
  return out;
}

bool RunResult::all_hold() const {
  for (const Verdict& v : Verdicts()) {
    if (!v.holds) return false;
  }
  return true;
}

namespace {

constexpr double kDt = 1e-3;
constexpr int kPlannerEvery = 5;  // 200 Hz

// A nominal motion moved onto a world target (its reference's centroid, in x and y),
// the offset rewritten in place at each start: no allocation.
class ShiftedMotion final : public ds::NominalMotion {
 public:
  explicit ShiftedMotion(std::shared_ptr<ds::NominalMotion> inner)
      : inner_(std::move(inner)), reference_(inner_->reference()) {
    for (const Vec3& p : reference_.position)
      centroid_ += p / static_cast<double>(reference_.position.size());
  }
  void MoveTo(const Vec3& target) noexcept {
    offset_ = Vec3(target.x() - centroid_.x(), target.y() - centroid_.y(), 0.0);
    const auto& src = inner_->reference().position;
    for (std::size_t i = 0; i < src.size(); ++i) reference_.position[i] = src[i] + offset_;
  }
  Vec3 Velocity(const Vec3& x) const noexcept override { return inner_->Velocity(x - offset_); }
  const ds::Reference& reference() const noexcept override { return reference_; }

 private:
  std::shared_ptr<ds::NominalMotion> inner_;
  ds::Reference reference_;
  Vec3 centroid_ = Vec3::Zero(), offset_ = Vec3::Zero();
};

// Wiping presses: near a surface, the nominal velocity gets `press` m/s into it (the
// authors shift their reference 2 cm into the board for the same effect). The
// board's barrier bounds how deep that can go.
class PressingMotion final : public ds::NominalMotion {
 public:
  PressingMotion(ds::NominalMotion* inner, const std::vector<sim::Surface>* surfaces, double press)
      : inner_(inner), surfaces_(surfaces), press_(press) {}
  Vec3 Velocity(const Vec3& x) const noexcept override {
    Vec3 v = inner_->Velocity(x);
    for (const sim::Surface& s : *surfaces_) {
      if (s.distance(x) < 0.015) {
        v -= press_ * s.normal(x);
        break;
      }
    }
    return v;
  }
  const ds::Reference& reference() const noexcept override { return inner_->reference(); }

 private:
  ds::NominalMotion* inner_;
  const std::vector<sim::Surface>* surfaces_;
  double press_;
};

Diagnostic Problem(const std::string& source, std::string message, SourceLocation where = {},
                   Severity severity = Severity::kError) {
  Diagnostic d;
  d.source = source;
  d.location = where;
  d.severity = severity;
  d.message = std::move(message);
  return d;
}

// Where an obstacle's barrier sits in the motion planner's configuration.
// A moving obstacle faster than this (m/s) has jumped rather than moved.
constexpr double kMaxObstacleSpeed = 3.0;

struct Barrier {
  enum class Kind : std::uint8_t { kHalfSpace, kSphere, kCapsule };
  Kind kind = Kind::kHalfSpace;
  int index = 0;     // among the barriers of its kind
  int obstacle = 0;  // in World::Obstacles()
};

// An obstacle's barrier: a plane or a box's top face as a half-space (the tool works
// above it), a sphere as a keep-out sphere, a cylinder or capsule as a capsule; the
// margin widens it (or, negative, lets the pad press in).
void SetBarrier(const sim::Shape& s, double margin, motion::MotionConfig& c, Barrier& b, bool add) {
  switch (s.kind) {
    case sim::Shape::Kind::kPlane:
    case sim::Shape::Kind::kBox:
    case sim::Shape::Kind::kPatch: {
      const Vec3 n = s.kind == sim::Shape::Kind::kPlane ? s.axis : Vec3(Vec3::UnitZ());
      const double offset = s.kind == sim::Shape::Kind::kPlane ? n.dot(s.center) : sim::TopOf(s);
      const motion::HalfSpace h{n, offset + margin};
      b.kind = Barrier::Kind::kHalfSpace;
      if (add) {
        b.index = static_cast<int>(c.half_spaces.size());
        c.half_spaces.push_back(h);
      } else {
        c.half_spaces[static_cast<std::size_t>(b.index)] = h;
      }
      break;
    }
    case sim::Shape::Kind::kSphere: {
      const motion::Sphere sp{s.center, s.radius + margin};
      b.kind = Barrier::Kind::kSphere;
      if (add) {
        b.index = static_cast<int>(c.spheres.size());
        c.spheres.push_back(sp);
      } else {
        c.spheres[static_cast<std::size_t>(b.index)] = sp;
      }
      break;
    }
    case sim::Shape::Kind::kCylinder:
    case sim::Shape::Kind::kCapsule: {
      const motion::Capsule cap{s.center - s.half_length * s.axis, s.center + s.half_length * s.axis,
                                s.radius + margin};
      b.kind = Barrier::Kind::kCapsule;
      if (add) {
        b.index = static_cast<int>(c.capsules.size());
        c.capsules.push_back(cap);
      } else {
        c.capsules[static_cast<std::size_t>(b.index)] = cap;
      }
      break;
    }
  }
}

void AddBarrier(const sim::Shape& s, double margin, motion::MotionConfig& c, Barrier& b) {
  SetBarrier(s, margin, c, b, true);
}

// Distance from x to a solid (a person's body), m.
double SolidDistance(const sim::Shape& s, const Vec3& x) noexcept {
  switch (s.kind) {
    case sim::Shape::Kind::kSphere:
      return (x - s.center).norm() - s.radius;
    case sim::Shape::Kind::kCylinder:
    case sim::Shape::Kind::kCapsule: {
      const double along = std::clamp((x - s.center).dot(s.axis), -s.half_length, s.half_length);
      return (x - (s.center + along * s.axis)).norm() - s.radius;
    }
    case sim::Shape::Kind::kBox:
      return ((x - s.center).cwiseAbs() - s.half).cwiseMax(0.0).norm();
    default:
      return sim::SignedDistance(s, x);
  }
}

}  // namespace

struct RunnerImpl {
  Scenario scenario;
  spec::Spec spec;
  std::unique_ptr<task::Planner> planner;
  task::Assumptions assumptions;
  std::unique_ptr<sim::World> world;
  std::unique_ptr<sim::Plant> plant;
  std::vector<sim::Surface> surfaces;
  motion::MotionConfig motion_config;
  std::vector<int> observation_index;  // spec observation i -> world observation
  // Per behaviour: its nominal motion (pressing wrapper) or its reach task.
  std::vector<std::shared_ptr<ds::NominalMotion>> loaded;
  std::vector<std::unique_ptr<ShiftedMotion>> shifted;
  std::vector<std::unique_ptr<PressingMotion>> pressing;
  std::vector<std::string> anchors;
  std::vector<sim::Obstacle> obstacles;  // the world's, in its order
  std::vector<Barrier> barriers;         // where each obstacle sits in motion_config
};

Runner::Runner(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Runner::~Runner() = default;

Result<std::unique_ptr<Runner>> Runner::Create(const Scenario& sc) {
  using R = Result<std::unique_ptr<Runner>>;
  auto impl = std::make_unique<Impl>();
  impl->scenario = sc;
  Result<spec::Spec> spec = spec::LoadSpecFile(sc.spec);
  if (!spec.ok()) return R::Failure(spec.diagnostics());
  std::vector<Diagnostic> problems = spec.diagnostics();  // warnings
  impl->spec = std::move(spec).value();
  const spec::Spec& sp = impl->spec;
  try {
    impl->world = sim::MakeSceneWorld(sc.scene);
  } catch (const std::invalid_argument& e) {
    problems.push_back(Problem(sc.scene_path, e.what()));
    return R::Failure(std::move(problems));
  }
  const std::string world_name = "scene " + sc.scene_path;
  // Observations: every one the spec reads must come from the world.
  const std::vector<std::string> provided = impl->world->observation_names();
  for (const spec::Observation& o : sp.observations) {
    const auto it = std::find(provided.begin(), provided.end(), o.name);
    if (it == provided.end()) {
      std::string list;
      for (const auto& p : provided) list += (list.empty() ? "" : ", ") + p;
      problems.push_back(Problem(sp.source, "the spec observes '" + o.name + "', which the " +
                                                world_name + " does not provide (it provides " +
                                                list + ")",
                                 o.where));
      continue;
    }
    impl->observation_index.push_back(static_cast<int>(it - provided.begin()));
  }
  // Plant and world surfaces.
  if (sc.plant == "kinematic") {
    impl->plant = std::make_unique<sim::KinematicSim>();
  } else if (sc.plant == "mujoco" && sim::MujocoAvailable()) {
    impl->plant = std::make_unique<sim::MujocoSim>(*impl->world);
  } else {
    problems.push_back(
        Problem(sc.source, "plant '" + sc.plant +
                               "' is not available in this build (install libmujoco-dev and "
                               "reconfigure, or use plant: kinematic)",
                sc.plant_where));
  }
  impl->surfaces = impl->world->Surfaces();
  // Behaviours: motions loaded (and moved or pressing), reach targets checked.
  const std::vector<std::string> targets = impl->world->target_names();
  impl->loaded.resize(sp.behaviours.size());
  impl->shifted.resize(sp.behaviours.size());
  impl->pressing.resize(sp.behaviours.size());
  impl->anchors.resize(sp.behaviours.size());
  for (std::size_t b = 0; b < sp.behaviours.size(); ++b) {
    const spec::Behaviour& beh = sp.behaviours[b];
    if (beh.kind == spec::BehaviourKind::kReach) {
      if (!beh.reach.target_position &&
          std::find(targets.begin(), targets.end(), beh.reach.target) == targets.end())
        problems.push_back(
            Problem(sp.source, "behaviour '" + beh.name + "' reaches '" + beh.reach.target +
                                   "', which is not a target of the " + world_name,
                    beh.where));
      continue;
    }
    const auto it = sc.motions.find(beh.motion);
    if (it == sc.motions.end()) {
      problems.push_back(Problem(sp.source,
                                 "behaviour '" + beh.name + "' runs motion '" + beh.motion +
                                     "', which the scenario " + sc.source +
                                     " does not bind: add it to its 'motions'",
                                 beh.where));
      continue;
    }
    Result<ds::MotionModel> model = ds::LoadMotionModel(it->second.model);
    if (!model.ok()) {
      for (const auto& d : model.diagnostics()) problems.push_back(d);
      continue;
    }
    impl->loaded[b] = model.value().motion;
    ds::NominalMotion* base = impl->loaded[b].get();
    if (!it->second.anchor.empty()) {
      if (std::find(targets.begin(), targets.end(), it->second.anchor) == targets.end()) {
        problems.push_back(
            Problem(sc.source, "motion '" + beh.motion + "' is moved onto '" + it->second.anchor +
                                   "', which is not a target of the " + world_name,
                    it->second.where));
        continue;
      }
      impl->shifted[b] = std::make_unique<ShiftedMotion>(impl->loaded[b]);
      impl->anchors[b] = it->second.anchor;
      base = impl->shifted[b].get();
    }
    impl->pressing[b] = std::make_unique<PressingMotion>(base, &impl->surfaces, sc.press);
  }
  // A binding no behaviour uses: a mistake in a name, most likely.
  for (const auto& [name, binding] : sc.motions) {
    bool used = false;
    for (const spec::Behaviour& beh : sp.behaviours) used = used || beh.motion == name;
    if (!used) {
      problems.push_back(Problem(sc.source,
                                 "motion '" + name + "' is bound but no behaviour of the spec " +
                                     sp.source + " runs it",
                                 binding.where, Severity::kWarning));
    }
  }
  if (HasErrors(problems)) return R::Failure(std::move(problems));
  // The task planner, and the motion planner's safety set: the scene's obstacles and
  // its workspace.
  Result<task::PlannerConfig> config = task::BuildPlannerConfig(sp);
  if (!config.ok()) {
    for (const Diagnostic& d : config.diagnostics()) problems.push_back(d);
    return R::Failure(std::move(problems));
  }
  impl->planner = std::make_unique<task::Planner>(std::move(config).value());
  impl->assumptions = task::Assumptions(sp);
  impl->obstacles = impl->world->Obstacles();
  for (std::size_t i = 0; i < impl->obstacles.size(); ++i) {
    Barrier b;
    b.obstacle = static_cast<int>(i);
    AddBarrier(impl->obstacles[i].shape, impl->obstacles[i].margin, impl->motion_config, b);
    impl->barriers.push_back(b);
  }
  impl->motion_config.workspace.min = sc.scene.workspace_min;
  impl->motion_config.workspace.max = sc.scene.workspace_max;
  return R(std::unique_ptr<Runner>(new Runner(std::move(impl))), std::move(problems));
}

namespace {

// Where a reach behaviour goes now: its fixed position, or the world's named target.
Vec3 ReachTarget(const RunnerImpl& m, const spec::Behaviour& beh) noexcept {
  Vec3 target = beh.reach.target_position.value_or(Vec3::Zero());
  if (!beh.reach.target_position) m.world->Target(beh.reach.target, target);
  return target;
}

}  // namespace

// The loop's state between ticks: what Run kept in locals, so that a live session
// (the dashboard) can tick it one millisecond at a time.
struct Session::State {
  RunnerImpl& m;
  RunResult r;
  motion::MotionPlanner mp;
  control::CommandShaper shaper;
  long ticks = 0, log_every = 10, k = 0;
  std::vector<float> tick_us;
  std::size_t next_event = 0;
  int current = -2;  // nothing yet
  bool reach_done = false, reach_told = false;
  task::Valuation sigma = 0;
  motion::MotionOutput out;
  Vec3 v = Vec3::Zero();
  // Live commands, queued by other threads and applied at the start of a tick.
  std::mutex queue_mutex;
  std::vector<LiveCommand> queue, draining;
  task::Valuation override_mask = 0, override_value = 0;
  std::chrono::steady_clock::time_point wall0;
  motion::MotionConfig moving;  // scratch for the barriers of moving obstacles
  Vec3 reach_target = Vec3::Zero();  // where the running reach's target was last tick
  // Where each obstacle's shape was last tick, for the velocity of moving ones.
  std::array<Vec3, motion::kMaxBarriers> obstacle_at;
  State(RunnerImpl& impl) : m(impl), mp(impl.motion_config), moving(impl.motion_config) {
    obstacle_at.fill(Vec3::Zero());
    for (std::size_t i = 0; i < m.obstacles.size() && i < obstacle_at.size(); ++i)
      obstacle_at[i] = m.world->ObstacleShape(static_cast<int>(i)).center;
  }
};

Session::Session(RunnerImpl& m, const RunOptions& options) : state_(std::make_unique<State>(m)) {
  State& st = *state_;
  const Scenario& sc = m.scenario;
  const spec::Spec& sp = m.spec;
  RunResult& r = st.r;
  r.duration = options.duration > 0 ? options.duration : sc.duration;
  r.plant = m.plant->name();
  r.world_name = sc.scene.name.empty() ? sc.scene_path : sc.scene.name;
  r.scene = sc.scene;
  r.scenario_name = sc.name;
  for (const auto& b : sp.behaviours) r.behaviours.push_back(b.name);
  for (const auto& o : sp.observations) r.observations.push_back(o.name);
  r.events = sc.events;
  r.events.reserve(sc.events.size() + 1024);  // room for live events
  // Fresh state for the episode (the world is rebuilt: a runner can run again).
  m.world = sim::MakeSceneWorld(sc.scene);
  m.plant->Reset(sc.start);
  m.plant->SetSurfaces(m.surfaces);
  m.planner->Reset();
  st.ticks = std::lround(r.duration / kDt);
  st.log_every = std::max(1L, std::lround(options.log_every / kDt));
  // Everything the loop writes, sized up front.
  r.log.reserve(static_cast<std::size_t>(st.ticks / st.log_every + 2));
  r.letters.reserve(static_cast<std::size_t>(st.ticks / kPlannerEvery + 2));
  r.letter_times.reserve(static_cast<std::size_t>(st.ticks / kPlannerEvery + 2));
  for (const spec::Assumption& a : sp.assumptions) r.assumptions.push_back(a.text);
  r.reaches.reserve(1024);
  r.switches.reserve(4096);
  r.pushes.reserve(sc.events.size() + 1024);
  for (const auto& e : sc.events) {
    if (e.kind == sim::WorldEvent::Kind::kPush)
      r.pushes.push_back({e.t, e.t + e.duration, e.force.norm(), -1});
  }
  st.tick_us.assign(static_cast<std::size_t>(st.ticks), 0.0f);
  st.queue.reserve(256);
  st.draining.reserve(256);
  st.wall0 = std::chrono::steady_clock::now();
}

Session::~Session() = default;

bool Session::finished() const noexcept { return state_->k >= state_->ticks; }
double Session::time() const noexcept { return static_cast<double>(state_->k) * kDt; }
const RunResult& Session::result() const noexcept { return state_->r; }

bool Session::Push(const LiveCommand& c) {
  State& st = *state_;
  std::lock_guard<std::mutex> lock(st.queue_mutex);
  if (st.queue.size() >= st.queue.capacity()) return false;
  st.queue.push_back(c);
  return true;
}

void Session::Tick() noexcept {
  State& st = *state_;
  if (st.k >= st.ticks) return;
  RunnerImpl& m = st.m;
  const Scenario& sc = m.scenario;
  const spec::Spec& sp = m.spec;
  RunResult& r = st.r;
  motion::MotionPlanner& mp = st.mp;
  control::CommandShaper& shaper = st.shaper;
  motion::MotionOutput& out = st.out;
  const long k = st.k;
  auto& next_event = st.next_event;
  auto& current = st.current;
  auto& reach_done = st.reach_done;
  auto& reach_told = st.reach_told;
  auto& sigma = st.sigma;
  auto& tick_us = st.tick_us;
  const long log_every = st.log_every;
  // Live commands: world events now, observation overrides.
  {
    std::unique_lock<std::mutex> lock(st.queue_mutex, std::try_to_lock);
    if (lock.owns_lock() && !st.queue.empty()) st.draining.swap(st.queue);
  }
  for (LiveCommand& c : st.draining) {
    if (c.kind == LiveCommand::Kind::kOverride) {
      const task::Valuation bit = task::Valuation{1} << c.observation;
      if (c.value < 0) {
        st.override_mask &= ~bit;
      } else {
        st.override_mask |= bit;
        st.override_value = c.value ? (st.override_value | bit) : (st.override_value & ~bit);
      }
      continue;
    }
    c.event.t = static_cast<double>(k) * kDt;
    m.world->Apply(c.event);
    if (r.events.size() < r.events.capacity()) r.events.push_back(c.event);
    if (c.event.kind == sim::WorldEvent::Kind::kPush && r.pushes.size() < r.pushes.capacity())
      r.pushes.push_back({c.event.t, c.event.t + c.event.duration, c.event.force.norm(), -1});
  }
  st.draining.clear();
  const double t = static_cast<double>(k) * kDt;
  const sim::PlantState& s = m.plant->state();
  // Events due.
  while (next_event < sc.events.size() && sc.events[next_event].t <= t + 1e-12) {
    m.world->Apply(sc.events[next_event]);
    ++next_event;
  }
  const auto c0 = std::chrono::steady_clock::now();
  // 200 Hz: the task planner.
  if (k % kPlannerEvery == 0) {
    task::Valuation now = Observations();
    const bool durative =
        current >= 0 && sp.behaviours[static_cast<std::size_t>(current)].durative();
    ReachEpisode* reach = durative && !r.reaches.empty() ? &r.reaches.back() : nullptr;
    // A reach is complete once within ε of its target (judged at 1 kHz below) or past
    // its deadline t*.
    bool complete = true;
    if (reach && !reach_done) {
      const bool within = reach->reached_at >= 0;
      complete = within || t - reach->start >= reach->deadline;
      if (within && !reach_told) {
        reach_told = true;
        m.world->OnReached(reach->target, t);
        // The world may have changed at once (the gripper closed): read it again.
        now = Observations();
      }
      if (complete) reach_done = true;
    }
    sigma = now;
    const task::Decision d = m.planner->Tick(sigma, complete);
    if (d.status == task::PlanStatus::kDeadlock) ++r.deadlock_ticks;
    if (d.status == task::PlanStatus::kRejected) ++r.rejected_ticks;
    // The run's word: the letter of the period that ended, as the planner read it.
    if (d.stepped && r.letters.size() < r.letters.capacity()) {
      r.letters.emplace_back(d.letter_sigma_u, d.letter_behaviour);
      r.letter_times.push_back(t);
    }
    if (d.new_instance || d.behaviour != current) {
      // A switch before the reach was met or missed interrupts it.
      if (reach && !reach_done && d.behaviour != current) reach->interrupted = true;
      if (d.behaviour != current && r.switches.size() < r.switches.capacity())
        r.switches.emplace_back(t, d.behaviour);
      const int previous = current;
      current = d.behaviour;
      if (current < 0) {
        mp.SetHold(t);
      } else {
        const spec::Behaviour& beh = sp.behaviours[static_cast<std::size_t>(current)];
        if (beh.durative()) {
          motion::ReachTask task;
          const Vec3 target = ReachTarget(m, beh);
          // Chosen again right after it was met, still within its ε (the world has not
          // caught up yet, e.g. the gripper is closing): the same episode goes on.
          const bool again = previous == current && reach && reach->reached_at >= 0 &&
                             (s.x - target).norm() <= beh.reach.epsilon;
          if (again) {
            ++reach->repeats;
          } else {
            task.target = target;
            st.reach_target = target;
            task.epsilon = beh.reach.epsilon;
            task.speed = beh.reach.speed;
            task.deadline = beh.reach.deadline;
            mp.SetReach(task, s.x, t);
            reach_done = false;
            reach_told = false;
            if (r.reaches.size() < r.reaches.capacity()) {
              ReachEpisode e;
              e.behaviour = current;
              e.target = beh.reach.target;  // short names: no allocation beyond SSO
              e.position = target;
              e.start = t;
              e.epsilon = task.epsilon;
              e.deadline = task.deadline > 0 ? task.deadline
                                             : std::max(1e-3, (s.x - target).norm() / task.speed);
              e.min_distance = (s.x - target).norm();
              if (e.min_distance <= task.epsilon) e.reached_at = t;  // satisfied at once
              r.reaches.push_back(std::move(e));
            }
          }
        } else {
          const auto b = static_cast<std::size_t>(current);
          if (m.shifted[b]) {
            Vec3 anchor;
            if (m.world->Target(m.anchors[b], anchor)) m.shifted[b]->MoveTo(anchor);
          }
          mp.SetNominal(m.pressing[b].get(), t);
        }
      }
    }
  }
  // 1 kHz: the motion planner and the output stage.
  const motion::StepStatus step_status = mp.Step(s.x, t, out);
  if (step_status == motion::StepStatus::kRelaxed) ++r.qp_relaxed;
  shaper.Command(out.x_ref_dot, t);
  st.v = shaper.Shape(t, kDt);
  const Vec3& v = st.v;
  tick_us[static_cast<std::size_t>(k)] =
      std::chrono::duration<float, std::micro>(std::chrono::steady_clock::now() - c0).count();
  r.min_barrier = std::min(r.min_barrier, out.barrier);
  // People: the tool's clearance from each present person's body, against its margin.
  for (std::size_t i = 0; i < m.obstacles.size(); ++i) {
    if (!m.obstacles[i].person) continue;
    const sim::Shape shape = m.world->ObstacleShape(static_cast<int>(i));
    if (shape.center.z() > 50.0) continue;  // not present
    const double d = SolidDistance(shape, s.x);
    r.min_person_distance = std::min(r.min_person_distance, d);
    r.min_person_clearance = std::min(r.min_person_clearance, d - m.obstacles[i].margin);
  }
  // The plant and the world.
  const Vec3 push = m.world->PushForce(t);
  m.plant->Step({v, push}, kDt);
  m.world->Update(m.plant->state(), t + kDt, kDt);
  // Moving obstacles (people, bodies moved by events): their barriers follow.
  for (std::size_t i = 0; i < m.obstacles.size(); ++i) {
    if (!m.obstacles[i].moves) continue;
    Barrier& b = m.barriers[i];
    const sim::Shape shape = m.world->ObstacleShape(static_cast<int>(i));
    // Its velocity over the last tick; faster than a person's hand moves (a visit's
    // start or end, a move at once) is a jump, which no velocity describes.
    Vec3 velocity = (shape.center - st.obstacle_at[i]) / kDt;
    if (velocity.norm() > kMaxObstacleSpeed) velocity.setZero();
    st.obstacle_at[i] = shape.center;
    motion::MotionConfig& c = st.moving;
    SetBarrier(shape, m.obstacles[i].margin, c, b, false);
    switch (b.kind) {
      case Barrier::Kind::kHalfSpace:
        mp.UpdateHalfSpace(b.index, c.half_spaces[static_cast<std::size_t>(b.index)], velocity);
        break;
      case Barrier::Kind::kSphere:
        mp.UpdateSphere(b.index, c.spheres[static_cast<std::size_t>(b.index)], velocity);
        break;
      case Barrier::Kind::kCapsule:
        mp.UpdateCapsule(b.index, c.capsules[static_cast<std::size_t>(b.index)], velocity);
        break;
    }
  }
  // A reach's target that moves (a person's hand): the tube and the episode follow it.
  if (current >= 0 && !r.reaches.empty() && current == r.reaches.back().behaviour) {
    const spec::Behaviour& beh = sp.behaviours[static_cast<std::size_t>(current)];
    Vec3 target = st.reach_target;
    if (beh.durative() && !beh.reach.target_position &&
        m.world->Target(beh.reach.target, target)) {
      Vec3 velocity = (target - st.reach_target) / kDt;
      // Faster than the tool may go is a jump (another stain seen, say), not a motion.
      if (velocity.norm() > m.motion_config.max_speed) velocity.setZero();
      mp.UpdateReachTarget(target, velocity);
      st.reach_target = target;
      r.reaches.back().position = target;
    }
  }
  // The reach, judged on the state the world sees: within ε of its target.
  if (!r.reaches.empty() && !reach_done && current == r.reaches.back().behaviour) {
    ReachEpisode& e = r.reaches.back();
    const double dist = (m.plant->state().x - e.position).norm();
    e.min_distance = std::min(e.min_distance, dist);
    if (e.reached_at < 0 && dist <= e.epsilon) e.reached_at = t + kDt;
  }
  // Recovery from pushes: back within 1 cm of a nominal motion's reference.
  for (PushRecovery& p : r.pushes) {
    if (p.recovered_at < 0 && t >= p.end && current >= 0 &&
        !sp.behaviours[static_cast<std::size_t>(current)].durative() &&
        std::sqrt(out.lyapunov) < 0.01)
      p.recovered_at = t;
  }
  if (k % log_every == 0) {
    LogRecord rec;
    rec.t = t;
    rec.q = s.q;
    rec.x = s.x;
    rec.x_ref_dot = v;
    rec.target = out.target;
    rec.behaviour = current;
    const task::Decision& last = m.planner->last_decision();
    rec.state = last.state;
    rec.state_set = last.num_states_in_set;
    rec.plan_status = static_cast<std::uint8_t>(last.status);
    rec.sigma_u = sigma;
    rec.barrier = out.barrier;
    rec.stl_barrier = out.stl_barrier;
    rec.lyapunov = out.lyapunov;
    rec.eta = out.eta;
    rec.contact_force = m.plant->state().contact_force.norm();
    rec.qp_status = static_cast<std::uint8_t>(out.qp_status);
    rec.blending = out.blending;
    r.log.push_back(rec);
  }
  ++st.k;
}

task::Valuation Session::Observations() const noexcept {
  const State& st = *state_;
  task::Valuation now = 0;
  for (std::size_t i = 0; i < st.m.observation_index.size(); ++i)
    if (st.m.world->Observe(st.m.observation_index[i])) now |= task::Valuation{1} << i;
  return (now & ~st.override_mask) | (st.override_value & st.override_mask);
}

Snapshot Session::Look() const noexcept {
  const State& st = *state_;
  const sim::PlantState& s = st.m.plant->state();
  Snapshot snap;
  snap.t = static_cast<double>(st.k) * kDt;
  snap.q = s.q;
  snap.x = s.x;
  snap.x_ref_dot = st.v;
  snap.target = st.out.target;
  snap.behaviour = st.current;
  const task::Decision& d = st.m.planner->last_decision();
  snap.state = d.state;
  snap.next_state = d.next_state;
  snap.distance = d.distance;
  snap.state_set = d.num_states_in_set;
  snap.plan_status = static_cast<int>(d.status);
  snap.sigma_u = st.sigma;
  snap.override_mask = st.override_mask;
  snap.barrier = st.out.barrier;
  snap.stl_barrier = st.out.stl_barrier;
  snap.lyapunov = st.out.lyapunov;
  snap.eta = st.out.eta;
  snap.speed = s.x_dot.norm();
  snap.contact_force = s.contact_force.norm();
  snap.visuals = st.m.world->Visuals(snap.visual.data(), static_cast<int>(snap.visual.size()));
  return snap;
}

RunResult Session::Finish() {
  State& st = *state_;
  RunnerImpl& m = st.m;
  RunResult& r = st.r;
  motion::MotionPlanner& mp = st.mp;
  control::CommandShaper& shaper = st.shaper;
  auto& tick_us = st.tick_us;
  r.duration = static_cast<double>(st.k) * kDt;
  tick_us.resize(static_cast<std::size_t>(st.k));
  r.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - st.wall0).count();
  // A reach neither met nor past its deadline when the run ended is unfinished.
  for (ReachEpisode& e : r.reaches) {
    if (!e.interrupted && e.reached_at < 0 && e.start + e.deadline > r.duration) e.unfinished = true;
  }
  r.qp_infeasible = mp.counters().infeasible;
  r.watchdog_trips = shaper.watchdog_trips();
  r.world = m.world->stats();
  // Loop timing.
  std::sort(tick_us.begin(), tick_us.end());
  if (!tick_us.empty()) {
    r.tick_p50_us = tick_us[tick_us.size() / 2];
    r.tick_p99_us = tick_us[std::min(tick_us.size() - 1, tick_us.size() * 99 / 100)];
    r.tick_max_us = tick_us.back();
  }
  // The spec on the run's word and the planner's continuation from where it ended.
  r.word = task::JudgeWord(*m.planner, r.letters, m.planner->state());
  if (r.word.violated) {
    r.violated_at = r.word.violated_at < r.letter_times.size() ? r.letter_times[r.word.violated_at]
                                                               : r.duration;
  }
  // The environment assumptions on the same word; the running period's observations
  // follow the last letter.
  for (std::size_t i = 0; i < r.letters.size() && !m.assumptions.empty(); ++i) {
    const task::Valuation next =
        i + 1 < r.letters.size() ? r.letters[i + 1].first : m.planner->state().sigma_u;
    std::size_t broken = 0;
    if (!m.assumptions.Allows(i, r.letters[i].first, r.letters[i].second, next, &broken)) {
      r.assumption_broken_at = r.letter_times[i];
      r.assumption_broken = m.assumptions.text(broken);
      break;
    }
  }
  // The running period's observations, which no letter holds yet, against the invariants.
  if (r.assumption_broken_at < 0 && !m.assumptions.empty() && m.planner->state().started &&
      !m.assumptions.Possible(m.planner->state().sigma_u)) {
    r.assumption_broken_at = r.duration;
    r.assumption_broken = "an invariant, by the observations at the end of the run";
  }
  r.goals = m.world->Goals();
  return std::move(r);
}

const spec::Spec& Runner::spec() const noexcept { return impl_->spec; }
const Scenario& Runner::scenario() const noexcept { return impl_->scenario; }
const task::PlannerConfig& Runner::planner_config() const noexcept {
  return impl_->planner->config();
}

std::unique_ptr<Session> Runner::Start(const RunOptions& options) {
  return std::unique_ptr<Session>(new Session(*impl_, options));
}

RunResult Runner::Run(const RunOptions& options) {
  Session session(*impl_, options);
  if (options.loop_hook) options.loop_hook(true);
  while (!session.finished()) session.Tick();
  if (options.loop_hook) options.loop_hook(false);
  return session.Finish();
}

}  // namespace rtlplan::runtime
