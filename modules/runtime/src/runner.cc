#include "rtlplan/runtime/runner.h"

#include "rtlplan/core/suggest.h"

#include "rtlplan/runtime/recorder.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <sstream>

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

namespace {

constexpr double kDt = kLoopPeriod;
constexpr int kPlannerEvery = kPlannerTicks;  // 200 Hz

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
      const motion::Capsule cap{s.center - s.half_length * s.axis,
                                s.center + s.half_length * s.axis, s.radius + margin};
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

}  // namespace

struct RunnerImpl;
void WarnUnreachable(const RunnerImpl& m, std::vector<Diagnostic>& problems);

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

// A reach whose fixed target (or via point) lies deeper than its ε inside an obstacle's
// barrier cannot arrive: a located warning at load time (a box keeps the tool above
// the plane of its top everywhere, so a target beside a box but below its top is one).
void WarnUnreachable(const RunnerImpl& m, std::vector<Diagnostic>& problems) {
  const spec::Spec& sp = m.spec;
  std::vector<std::pair<std::string, Vec3>> points;  // what, where
  for (const spec::Behaviour& beh : sp.behaviours) {
    if (beh.kind != spec::BehaviourKind::kReach) continue;
    points.clear();
    if (beh.reach.target_position) {
      points.emplace_back("its target", *beh.reach.target_position);
    } else {
      const int ti = m.scenario.scene.TargetIndex(beh.reach.target);
      if (ti >= 0) {
        const sim::Target& tg = m.scenario.scene.targets[static_cast<std::size_t>(ti)];
        if (tg.kind == sim::Target::Kind::kPoint)
          points.emplace_back("its target '" + tg.name + "'", tg.point + tg.offset);
      }
    }
    for (std::size_t v = 0; v < beh.reach.via.size(); ++v)
      points.emplace_back("its via point " + std::to_string(v + 1), beh.reach.via[v]);
    for (const auto& [what, x] : points) {
      for (const sim::Obstacle& o : m.obstacles) {
        const double depth = -BarrierClearance(o.shape, o.margin, x);
        if (depth <= beh.reach.epsilon || o.person) continue;
        // One the scenario's events move may be out of the way by then.
        const bool moved = std::any_of(
            m.scenario.events.begin(), m.scenario.events.end(), [&](const sim::WorldEvent& e) {
              return e.kind == sim::WorldEvent::Kind::kMove && e.name == o.name;
            });
        if (moved) continue;
        std::ostringstream text;
        text.precision(3);
        text << "reach '" << beh.name << "': " << what << " [" << x.x() << ", " << x.y() << ", "
             << x.z() << "] lies " << depth << " m inside the keep-out of obstacle '" << o.name
             << "'"
             << (o.shape.kind == sim::Shape::Kind::kBox ||
                         o.shape.kind == sim::Shape::Kind::kPlane ||
                         o.shape.kind == sim::Shape::Kind::kPatch
                     ? " (a box or plane keeps the tool on the far side of the plane of its top, "
                       "everywhere)"
                     : "")
             << ", more than its epsilon " << beh.reach.epsilon << " m: it cannot arrive";
        problems.push_back(Problem(sp.source, text.str(), beh.where, Severity::kWarning));
      }
    }
  }
}

Runner::Runner(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Runner::~Runner() = default;

Result<std::unique_ptr<Runner>> Runner::Create(const Scenario& sc, const PlantFactory& make_plant) {
  using R = Result<std::unique_ptr<Runner>>;
  auto impl = std::make_unique<Impl>();
  impl->scenario = sc;
  Result<spec::Spec> spec = spec::LoadSpecFile(sc.spec, sc.overrides);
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
      problems.push_back(Problem(sp.source,
                                 "the spec observes '" + o.name + "', which the " + world_name +
                                     " does not provide (it provides " + list + ")",
                                 o.where));
      continue;
    }
    impl->observation_index.push_back(static_cast<int>(it - provided.begin()));
  }
  // Plant and world surfaces.
  if (make_plant) {
    impl->plant = make_plant(*impl->world);
  } else if (sc.plant == "kinematic") {
    impl->plant = std::make_unique<sim::KinematicSim>();
  } else if (sc.plant == "mujoco" && sim::MujocoAvailable()) {
    impl->plant = std::make_unique<sim::MujocoSim>(*impl->world);
  } else {
    problems.push_back(Problem(sc.source,
                               "plant '" + sc.plant +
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
      if (beh.reach.via.size() > spec::ReachTask::kMaxVia)
        problems.push_back(Problem(sp.source,
                                   "behaviour '" + beh.name + "' has more than " +
                                       std::to_string(spec::ReachTask::kMaxVia) + " via points",
                                   beh.where));
      if (!beh.reach.target_position &&
          std::find(targets.begin(), targets.end(), beh.reach.target) == targets.end())
        problems.push_back(Problem(sp.source,
                                   "behaviour '" + beh.name + "' reaches '" + beh.reach.target +
                                       "', which is not a target of the " + world_name +
                                       DidYouMean(beh.reach.target, targets),
                                   beh.where));
      continue;
    }
    if (beh.kind == spec::BehaviourKind::kHold) continue;  // built in: nothing to bind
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
        problems.push_back(Problem(sc.source,
                                   "motion '" + beh.motion + "' is moved onto '" +
                                       it->second.anchor + "', which is not a target of the " +
                                       world_name,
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
      problems.push_back(Problem(
          sc.source,
          "motion '" + name + "' is bound but no behaviour of the spec " + sp.source + " runs it",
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
  WarnUnreachable(*impl, problems);
  return R(std::unique_ptr<Runner>(new Runner(std::move(impl))), std::move(problems));
}

namespace {

// Where a reach behaviour goes now: its fixed position, or the world's named target.
// The motion planner's reach task for a spec's reach to `target` (its deadline as given).
motion::ReachTask MotionTask(const spec::ReachTask& r, const Vec3& target) noexcept {
  motion::ReachTask task;
  task.target = target;
  task.epsilon = r.epsilon;
  task.speed = r.speed;
  task.deadline = r.deadline;
  task.orient = r.orientation.has_value();
  if (task.orient) {
    task.orientation = *r.orientation;
    task.angle_tolerance = r.angle_tolerance;
  }
  return task;
}

Vec3 ReachTarget(const RunnerImpl& m, const spec::Behaviour& beh) noexcept {
  Vec3 target = beh.reach.target_position.value_or(Vec3::Zero());
  if (!beh.reach.target_position) m.world->Target(beh.reach.target, target);
  return target;
}

}  // namespace

// The running reach, as far as the loop must know it: the planner is told it is
// complete once the tool is within ε of its target or t* has passed.
struct LoopReach {
  int behaviour = -1;
  const std::string* target = nullptr;
  Vec3 position = Vec3::Zero();  // where the target is now
  double start = 0, deadline = 0, epsilon = 0;
  bool orient = false;  // also an orientation, within angle_tolerance
  Quat orientation = Quat::Identity();
  double angle_tolerance = 0;
  double reached_at = -1;
  // Within ε (and θ_ε) of the target at pose (x, R).
  bool Within(const Vec3& x, const Mat3& rotation) const noexcept {
    return (x - position).norm() <= epsilon &&
           (!orient || OrientationError(orientation, Quat(rotation)).norm() <= angle_tolerance);
  }
  bool done = false;  // met or past t*: the planner has been told it is complete
  bool told = false;  // the world was told it was reached
  // Via points: the leg running (via.size(): the last, to the target) and when each leg
  // is due to end (its share of t* by length, fixed at the start).
  const spec::ReachTask* task = nullptr;
  std::size_t leg = 0;
  std::array<double, spec::ReachTask::kMaxVia + 1> leg_end{};
};

// The loop's state between ticks: what Run kept in locals, so that a live session
// (the dashboard) can tick it one millisecond at a time.
struct Session::State {
  RunnerImpl& m;
  motion::MotionPlanner mp;
  control::CommandShaper shaper;
  long ticks = 0, k = 0;
  std::size_t next_event = 0;
  int current = -2;  // nothing yet
  LoopReach reach;
  task::Valuation sigma = 0;
  motion::MotionOutput out;
  Vec3 v = Vec3::Zero(), w = Vec3::Zero();  // the shaped command: m/s, rad/s
  // Live commands, queued by other threads and applied at the start of a tick.
  std::mutex queue_mutex;
  std::vector<LiveCommand> queue, draining;
  task::Valuation override_mask = 0, override_value = 0;
  std::chrono::steady_clock::time_point wall0;
  motion::MotionConfig moving;  // scratch for the barriers of moving obstacles
  // Where each obstacle's shape was last tick, for the velocity of moving ones.
  std::array<Vec3, motion::kMaxBarriers> obstacle_at;
  std::unique_ptr<Recorder> recorder;
  TickRecord record;
  TickTimer timer;
  State(RunnerImpl& impl) : m(impl), mp(impl.motion_config), moving(impl.motion_config) {}

  // σu as the planner sees it: the world's observations, with the overrides.
  task::Valuation Observe() const noexcept {
    task::Valuation now = 0;
    for (std::size_t i = 0; i < m.observation_index.size(); ++i)
      if (m.world->Observe(m.observation_index[i])) now |= task::Valuation{1} << i;
    return (now & ~override_mask) | (override_value & override_mask);
  }

  // Live commands: world events now (and to the recorder), observation overrides.
  void ApplyCommands(double t) noexcept {
    {
      std::unique_lock<std::mutex> lock(queue_mutex, std::try_to_lock);
      if (lock.owns_lock() && !queue.empty()) draining.swap(queue);
    }
    for (LiveCommand& c : draining) {
      if (c.kind == LiveCommand::Kind::kOverride) {
        const task::Valuation bit = task::Valuation{1} << c.observation;
        if (c.value < 0) {
          override_mask &= ~bit;
        } else {
          override_mask |= bit;
          override_value = c.value ? (override_value | bit) : (override_value & ~bit);
        }
        continue;
      }
      c.event.t = t;
      const char* effect = m.world->Apply(c.event);
      recorder->Event(std::move(c.event), effect);
    }
    draining.clear();
  }

  // The 200 Hz planner tick: tells it whether the running reach is complete and
  // starts what it decides.
  void Plan(double t) noexcept {
    const spec::Spec& sp = m.spec;
    const sim::PlantState& s = m.plant->state();
    TickRecord& rec = record;
    task::Valuation now = Observe();
    const bool durative =
        current >= 0 && sp.behaviours[static_cast<std::size_t>(current)].durative();
    const bool running = durative && reach.behaviour == current;
    // A reach is complete once within ε of its target, and within θ_ε of its orientation
    // when it has one (judged at 1 kHz below), or past its deadline t*.
    bool complete = true;
    if (running && !reach.done) {
      const bool within = reach.reached_at >= 0;
      complete = within || t - reach.start >= reach.deadline;
      if (within && !reach.told) {
        reach.told = true;
        m.world->OnReached(*reach.target, t);
        // The world may have changed at once (the gripper closed): read it again.
        now = Observe();
      }
      if (complete) reach.done = true;
    }
    sigma = now;
    const task::Decision d = m.planner->Tick(sigma, complete);
    rec.planned = true;
    rec.decision = d;
    if (d.new_instance || d.behaviour != current) {
      // A switch before the reach was met or missed interrupts it.
      rec.reach_interrupted = running && !reach.done && d.behaviour != current;
      rec.switched = d.behaviour != current;
      const int previous = current;
      current = d.behaviour;
      if (current < 0) {
        mp.SetHold(t);
      } else if (sp.behaviours[static_cast<std::size_t>(current)].kind ==
                 spec::BehaviourKind::kHold) {
        reach = LoopReach{};
        mp.SetHold(t, s.x);  // where the tool is now
      } else {
        const spec::Behaviour& beh = sp.behaviours[static_cast<std::size_t>(current)];
        if (beh.durative()) {
          const Vec3 target = ReachTarget(m, beh);
          // Chosen again right after it was met, still within its ε (the world has not
          // caught up yet, e.g. the gripper is closing): the same episode goes on.
          const bool again = previous == current && running && reach.reached_at >= 0 &&
                             reach.Within(s.x, s.rotation);
          if (again) {
            rec.reach_chosen_again = true;
            m.world->OnStillAt(*reach.target, t);  // a person who came since is served
          } else {
            const motion::ReachTask task = MotionTask(beh.reach, target);
            reach = LoopReach{};
            reach.task = &beh.reach;
            if (beh.reach.via.empty()) {
              mp.SetReach(task, s.x, Quat(s.rotation), t);
              reach.deadline = mp.reach_deadline();  // given, or from the distance and the turn
            } else {
              reach.deadline = PlanLegs(task, s.x, Quat(s.rotation), t);
            }
            reach.orient = task.orient;
            reach.orientation = task.orientation;
            reach.angle_tolerance = task.orient ? task.angle_tolerance : 0.0;
            reach.behaviour = current;
            reach.target = &beh.reach.target;
            reach.position = target;
            reach.start = t;
            reach.epsilon = task.epsilon;
            if (reach.task->via.empty() && reach.Within(s.x, s.rotation))
              reach.reached_at = t;  // met at once
            rec.reach_started = true;
            rec.reach_target = reach.target;
            rec.reach_epsilon = reach.epsilon;
            rec.reach_deadline = reach.deadline;
            rec.reach_angle_tolerance = reach.angle_tolerance;
          }
        } else {
          reach = LoopReach{};
          const auto b = static_cast<std::size_t>(current);
          if (m.shifted[b]) {
            Vec3 anchor;
            if (m.world->Target(m.anchors[b], anchor)) m.shifted[b]->MoveTo(anchor);
          }
          mp.SetNominal(m.pressing[b].get(), t);
        }
      }
      if (current < 0) reach = LoopReach{};
    }
  }

  // A reach through via points: t* (given, or the path's length at the speed, the turn
  // included), shared among the legs by their lengths; the first leg starts. Returns t*.
  double PlanLegs(motion::ReachTask task, const Vec3& x, const Quat& q, double t) noexcept {
    const std::vector<Vec3>& via = reach.task->via;
    const std::size_t legs = via.size() + 1;
    std::array<double, spec::ReachTask::kMaxVia + 1> length{};
    double total = 0.0;
    Vec3 from = x;
    for (std::size_t i = 0; i < legs; ++i) {
      const Vec3& to = i < via.size() ? via[i] : task.target;
      length[i] = (to - from).norm();
      total += length[i];
      from = to;
    }
    const double angle =
        task.orient ? OrientationError(task.orientation.normalized(), q.normalized()).norm() : 0.0;
    const double blend = m.motion_config.mixing_duration;
    double deadline = task.deadline;
    if (deadline <= 0.0)
      deadline = std::max({blend, total / task.speed, angle / task.angular_speed});
    // The last leg turns the tool (the via legs do not) and starts with a blend: it keeps
    // that much of t* (at most half), and the legs share the rest by their lengths.
    const double reserve = std::min(0.5 * deadline, std::max(blend, angle / task.angular_speed));
    double along = 0.0;
    for (std::size_t i = 0; i < legs; ++i) {
      along += length[i];
      reach.leg_end[i] = t + (total > 0 ? (deadline - reserve) * along / total : 0.0);
    }
    reach.leg_end[legs - 1] = t + deadline;
    reach.leg = 0;
    StartLeg(task, x, q, t);
    return deadline;
  }

  // The running reach's current leg, from pose (x, q) at t: to its via point (position
  // only) or, the last, to the target with the task's orientation; due at its leg_end.
  void StartLeg(motion::ReachTask task, const Vec3& x, const Quat& q, double t) noexcept {
    const std::vector<Vec3>& via = reach.task->via;
    if (reach.leg < via.size()) {
      task.target = via[reach.leg];
      task.orient = false;
    }
    task.deadline = std::max(1e-3, reach.leg_end[reach.leg] - t);
    mp.SetReach(task, x, q, t);
  }

  // The warm-up, before tick 0: the controller's code and data are touched once so that
  // the first tick costs what the others do (no cold caches, no first-touch page faults,
  // no lazily built table): the planner decides from the initial observations and is
  // reset; a copy of the motion planner steps each behaviour and the hold at the start
  // pose; a copy of the output stage shapes a command. Nothing the run reads is changed.
  void WarmUp() {
    const spec::Spec& sp = m.spec;
    const sim::PlantState& s = m.plant->state();
    const Quat q(s.rotation);
    m.planner->Tick(Observe(), true);
    m.planner->Reset();
    motion::MotionPlanner scratch = mp;
    motion::MotionOutput scratch_out;
    for (std::size_t b = 0; b < sp.behaviours.size(); ++b) {
      const spec::Behaviour& beh = sp.behaviours[b];
      if (beh.durative()) {
        motion::ReachTask task = MotionTask(beh.reach, ReachTarget(m, beh));
        if ((task.target - s.x).norm() <= task.epsilon) task.target.x() += 2.0 * task.epsilon;
        scratch.SetReach(task, s.x, q, 0.0);
      } else if (m.pressing[b]) {
        scratch.SetNominal(m.pressing[b].get(), 0.0);
      } else {
        continue;
      }
      for (int i = 0; i < 2; ++i) scratch.Step(s.x, q, i * kDt, scratch_out);
    }
    scratch.SetHold(0.0);
    scratch.Step(s.x, q, 0.0, scratch_out);
    control::CommandShaper shaper_copy = shaper;
    shaper_copy.Command(scratch_out.x_ref_dot, scratch_out.omega_ref, 0.0);
    shaper_copy.Shape(0.0, kDt);
  }

  // Moving obstacles (people, bodies moved by events): their barriers follow, with
  // their velocity.
  void FollowObstacles() noexcept {
    for (std::size_t i = 0; i < m.obstacles.size(); ++i) {
      if (!m.obstacles[i].moves) continue;
      Barrier& b = m.barriers[i];
      const sim::Shape shape = m.world->ObstacleShape(static_cast<int>(i));
      // Its velocity over the last tick; faster than a person's hand moves (a visit's
      // start or end, a move at once) is a jump, which no velocity describes.
      Vec3 velocity = (shape.center - obstacle_at[i]) / kDt;
      if (velocity.norm() > kMaxObstacleSpeed) velocity.setZero();
      obstacle_at[i] = shape.center;
      motion::MotionConfig& c = moving;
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
  }

  // The running reach: its target may move (a person's hand), and the tube follows
  // it; it is judged on the pose the plant reports: within its ε of the target and, with
  // an orientation, within its θ_ε of it.
  void FollowReach(double t) noexcept {
    const spec::Spec& sp = m.spec;
    TickRecord& rec = record;
    if (current >= 0 && reach.behaviour == current) {
      const spec::Behaviour& beh = sp.behaviours[static_cast<std::size_t>(current)];
      const sim::PlantState& s = m.plant->state();
      const std::vector<Vec3>& via = beh.reach.via;
      // A via point passed (within ε): the next leg starts, under the same t*.
      if (reach.leg < via.size() && !reach.done && (s.x - via[reach.leg]).norm() <= reach.epsilon) {
        ++reach.leg;
        StartLeg(MotionTask(beh.reach, reach.position), s.x, Quat(s.rotation), t + kDt);
      }
      const bool last_leg = reach.leg >= via.size();
      Vec3 target = reach.position;
      if (!beh.reach.target_position && m.world->Target(beh.reach.target, target)) {
        Vec3 velocity = (target - reach.position) / kDt;
        // Faster than the tool may go is a jump (another stain seen, say), not a motion.
        if (velocity.norm() > m.motion_config.max_speed) velocity.setZero();
        if (last_leg) mp.UpdateReachTarget(target, velocity);
        reach.position = target;
      }
      if (!reach.done) {
        if (reach.reached_at < 0 && last_leg && reach.Within(s.x, s.rotation))
          reach.reached_at = t + kDt;
        rec.reach_tracked = true;
      }
      rec.reach_reached_at = reach.reached_at;
    }
    rec.reach_position = reach.position;
    rec.reach_goal = reach.task != nullptr && reach.leg < reach.task->via.size()
                         ? reach.task->via[reach.leg]
                         : reach.position;
  }
};

Session::Session(RunnerImpl& m, const RunOptions& options) : state_(std::make_unique<State>(m)) {
  State& st = *state_;
  const Scenario& sc = m.scenario;
  const double duration = options.duration > 0 ? options.duration : sc.duration;
  // Fresh state for the episode (the world is rebuilt: a runner can run again).
  m.world = sim::MakeSceneWorld(sc.scene);
  m.plant->Reset(sc.start);
  m.plant->SetSurfaces(m.surfaces);
  m.planner->Reset();
  st.obstacle_at.fill(Vec3::Zero());
  for (std::size_t i = 0; i < m.obstacles.size() && i < st.obstacle_at.size(); ++i)
    st.obstacle_at[i] = m.world->ObstacleShape(static_cast<int>(i)).center;
  st.ticks = std::lround(duration / kDt);
  st.recorder = std::make_unique<Recorder>(m.spec, sc, *m.world, m.obstacles, duration, st.ticks,
                                           std::max(1L, std::lround(options.log_every / kDt)),
                                           m.plant->name());
  st.queue.reserve(256);
  st.draining.reserve(256);
  st.WarmUp();
  st.wall0 = std::chrono::steady_clock::now();
  st.timer.Arm();
}

Session::~Session() = default;

bool Session::finished() const noexcept { return state_->k >= state_->ticks; }
double Session::time() const noexcept { return static_cast<double>(state_->k) * kDt; }
const RunResult& Session::result() const noexcept { return state_->recorder->result(); }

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
  motion::MotionOutput& out = st.out;
  const long k = st.k;
  const double t = static_cast<double>(k) * kDt;
  TickRecord& rec = st.record;
  rec = TickRecord{};
  rec.k = k;
  rec.t = t;
  st.ApplyCommands(t);
  const sim::PlantState& s = m.plant->state();
  rec.q = s.q;
  rec.x = s.x;
  // Events due.
  while (st.next_event < sc.events.size() && sc.events[st.next_event].t <= t + 1e-12) {
    st.recorder->Scheduled(st.next_event, m.world->Apply(sc.events[st.next_event]));
    ++st.next_event;
  }
  st.timer.Begin();
  if (k % kPlannerEvery == 0) st.Plan(t);  // 200 Hz: the task planner
  // 1 kHz: the motion planner and the output stage.
  rec.relaxed = st.mp.Step(s.x, Quat(s.rotation), t, out) == motion::StepStatus::kRelaxed;
  st.shaper.Command(out.x_ref_dot, out.omega_ref, t);
  st.v = st.shaper.Shape(t, kDt);
  st.w = st.shaper.angular();
  rec.compute = st.timer.End();
  // The plant and the world; the barriers and the reach follow what moved.
  sim::PlantCommand command;
  command.x_ref_dot = st.v;
  command.push_force = m.world->PushForce(t);
  command.omega_ref = st.w;
  m.plant->Step(command, kDt);
  m.world->Update(m.plant->state(), t + kDt, kDt);
  st.FollowObstacles();
  st.FollowReach(t);
  // What the tick did, for the recorder.
  rec.x_after = m.plant->state().x;
  rec.v = st.v;
  rec.w = st.w;
  rec.contact_force = m.plant->state().contact_force.norm();
  rec.behaviour = st.current;
  rec.sigma_u = st.sigma;
  rec.out = out;
  rec.last_decision = &m.planner->last_decision();
  st.recorder->Record(rec);
  ++st.k;
}

task::Valuation Session::Observations() const noexcept { return state_->Observe(); }

static_assert(std::tuple_size_v<decltype(Snapshot::barrier_volume)> >= motion::kMaxBarriers,
              "a snapshot holds every barrier the motion planner may have");

Snapshot Session::Look() const noexcept {
  const State& st = *state_;
  const sim::PlantState& s = st.m.plant->state();
  Snapshot snap;
  snap.t = static_cast<double>(st.k) * kDt;
  snap.q = s.q;
  snap.x = s.x;
  snap.x_ref_dot = st.v;
  snap.target = st.out.target;
  snap.behaviour = std::max(st.current, -1);  // before the first planner tick: none (hold)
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
  snap.rotation = s.rotation;
  snap.command_force = s.command_force;
  snap.visuals = st.m.world->Visuals(snap.visual.data(), static_cast<int>(snap.visual.size()));
  // The barriers as the motion planner has them now (a moving obstacle's follows it).
  for (std::size_t i = 0; i < st.m.obstacles.size() && i < snap.barrier_volume.size(); ++i) {
    const Barrier& b = st.m.barriers[i];
    const auto at = static_cast<std::size_t>(b.index);
    BarrierVolume& v = snap.barrier_volume[i];
    switch (b.kind) {
      case Barrier::Kind::kHalfSpace:
        v.kind = BarrierVolume::Kind::kHalfSpace;
        v.a = st.moving.half_spaces[at].normal;
        v.radius = st.moving.half_spaces[at].offset;
        break;
      case Barrier::Kind::kSphere:
        v.kind = BarrierVolume::Kind::kSphere;
        v.a = st.moving.spheres[at].center;
        v.radius = st.moving.spheres[at].radius;
        break;
      case Barrier::Kind::kCapsule:
        v.kind = BarrierVolume::Kind::kCapsule;
        v.a = st.moving.capsules[at].a;
        v.b = st.moving.capsules[at].b;
        v.radius = st.moving.capsules[at].radius;
        break;
    }
    std::snprintf(v.name, sizeof v.name, "%s", st.m.obstacles[i].name.c_str());
    v.person = st.m.obstacles[i].person;
    snap.barrier_volumes = static_cast<int>(i) + 1;
  }
  for (std::size_t i = 0; i < st.m.obstacles.size(); ++i) {
    if (!st.m.obstacles[i].person) continue;
    const sim::Shape shape = st.m.world->ObstacleShape(static_cast<int>(i));
    if (shape.center.z() > 50.0) continue;  // not present
    snap.person_distance = std::min(snap.person_distance, sim::SolidDistance(shape, s.x));
  }
  return snap;
}

const task::Planner& Session::planner() const noexcept { return *state_->m.planner; }

RunResult Session::Finish() {
  State& st = *state_;
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - st.wall0).count();
  return st.recorder->Finish(st.k, wall, *st.m.planner, st.m.assumptions,
                             st.mp.counters().infeasible, st.shaper.watchdog_trips(), *st.m.world,
                             st.timer.Totals());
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
