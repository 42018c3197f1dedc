#include "rtlplan/runtime/recording.h"
#include "rtlplan/task/planner.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "rtlplan/automata/automaton.h"
#include "rtlplan/control/panda.h"
#include "rtlplan/core/file.h"
#include "rtlplan/core/json_keys.h"
#include "rtlplan/logic/parser.h"
#include "rtlplan/runtime/events.h"
#include "rtlplan/runtime/recorder.h"
#include "rtlplan/sim/scene_world.h"

namespace rtlplan::runtime {

namespace {

using Json = nlohmann::json;

std::string Dump(const Json& j) { return j.dump(-1, ' ', false, Json::error_handler_t::replace); }

// Positions and angles to the micrometre and microradian (17 digits say nothing more
// of a simulated robot and triple the recording's size).
double Micro(double v) { return std::round(v * 1e6) / 1e6; }
Json Vec(const Vec3& v) { return Json::array({Micro(v.x()), Micro(v.y()), Micro(v.z())}); }
double Milli(float v) { return std::round(static_cast<double>(v) * 1e3) / 1e3; }

const char* ShapeName(sim::WorldVisual::Shape s) {
  switch (s) {
    case sim::WorldVisual::Shape::kBox:
      return "box";
    case sim::WorldVisual::Shape::kDisc:
      return "disc";
    case sim::WorldVisual::Shape::kCylinder:
      return "cylinder";
    case sim::WorldVisual::Shape::kCapsule:
      return "capsule";
    case sim::WorldVisual::Shape::kPatch:
      return "patch";
    default:
      return "sphere";
  }
}

const char* RoleName(sim::WorldVisual::Role r) {
  switch (r) {
    case sim::WorldVisual::Role::kBody:
      return "body";
    case sim::WorldVisual::Role::kStain:
      return "stain";
    case sim::WorldVisual::Role::kHoldable:
      return "holdable";
    default:
      return "person";
  }
}

constexpr const char* kShapes[] = {"box", "disc", "cylinder", "capsule", "patch", "sphere"};
constexpr const char* kRoles[] = {"body", "stain", "holdable", "person"};

std::string BehaviourName(const spec::Spec& sp, int b) {
  return b < 0 ? "hold" : sp.behaviours[static_cast<std::size_t>(b)].name;
}

Json ReachJson(const spec::Spec& sp, std::size_t i, const runtime::ReachEpisode& r) {
  Json j = {{"i", i},
            {"behaviour", BehaviourName(sp, r.behaviour)},
            {"target", r.target},
            {"start", r.start},
            {"deadline", r.deadline},
            {"epsilon", r.epsilon},
            {"reached_at", r.reached_at},
            {"min_distance", r.min_distance < 1e299 ? Json(r.min_distance) : Json(nullptr)},
            {"interrupted", r.interrupted},
            {"unfinished", r.unfinished}};
  if (r.angle_tolerance > 0) {  // full pose: the orientation's tolerance and closest angle
    j["angle_tolerance"] = r.angle_tolerance;
    j["min_angle"] = r.min_angle < 1e299 ? Json(r.min_angle) : Json(nullptr);
  }
  return j;
}

}  // namespace

std::string InfoJson(const runtime::Runner& runner) {
  const spec::Spec& sp = runner.spec();
  const automata::Automaton& a = runner.planner_config().automaton;
  Json j;
  const sim::Scene& scene = runner.scenario().scene;
  j["scenario"] = runner.scenario().name;
  j["world"] = scene.name;
  j["plant"] = runner.scenario().plant;
  j["duration"] = runner.scenario().duration;
  // The scene, for the page's controls: what can be clicked, dropped, chosen, ...
  Json sc;
  sc["bodies"] = Json::array();
  for (const sim::Body& b : scene.bodies) {
    sc["bodies"].push_back({{"name", b.name},
                            {"contact", b.contact},
                            {"wipeable", b.wipeable.has_value()},
                            {"obstacle", b.obstacle.has_value()}});
  }
  auto names = [](const auto& things) {
    Json list = Json::array();
    for (const auto& t : things) list.push_back(t.name);
    return list;
  };
  sc["holdables"] = names(scene.holdables);
  sc["timers"] = names(scene.timers);
  sc["flags"] = names(scene.flags);
  sc["people"] = names(scene.people);
  sc["choices"] = Json::array();
  for (const sim::Choice& c : scene.choices)
    sc["choices"].push_back({{"name", c.name}, {"options", c.options}});
  j["scene"] = sc;
  j["formula"] = sp.formula_text;
  j["observations"] = Json::array();
  for (const auto& o : sp.observations)
    j["observations"].push_back({{"name", o.name}, {"description", o.description}});
  j["behaviours"] = Json::array();
  for (const auto& b : sp.behaviours) {
    Json beh = {{"name", b.name},
                {"kind", b.durative()                           ? "reach"
                         : b.kind == spec::BehaviourKind::kHold ? "hold"
                                                                : "motion"}};
    // What it does, for the page's labels: the motion (and the target it is moved
    // onto), or the reach's target and its ε.
    if (b.kind == spec::BehaviourKind::kMotion) {
      beh["motion"] = b.motion;
      const auto bound = runner.scenario().motions.find(b.motion);
      if (bound != runner.scenario().motions.end() && !bound->second.anchor.empty())
        beh["at"] = bound->second.anchor;
    } else if (b.durative()) {
      beh["target"] = b.reach.target_position ? "a fixed point" : b.reach.target;
      beh["epsilon"] = b.reach.epsilon;
    }
    j["behaviours"].push_back(std::move(beh));
  }
  j["workspace"] = {{"min", Vec(scene.workspace_min)}, {"max", Vec(scene.workspace_max)}};
  Json aut;
  aut["states"] = a.num_states();
  aut["initial"] = a.initial();
  aut["accepting"] = Json::array();
  aut["edges"] = Json::array();
  for (std::uint32_t s = 0; s < a.num_states(); ++s) {
    aut["accepting"].push_back(a.is_accepting(s));
    for (const auto& e : a.out(s))
      aut["edges"].push_back(
          {{"from", s}, {"to", e.dst}, {"label", automata::LabelToString(e.label, a.aps())}});
  }
  j["automaton"] = aut;
  return Dump(j);
}

// --- Frames -------------------------------------------------------------------------

struct FrameMaker::Impl {
  const runtime::Runner& runner;
  const spec::Spec& sp;
  task::Planner planner;  // pure queries (walks, enabled edges); the session's own runs the loop
  control::PandaModel panda{0.12};
  std::size_t switches_seen = 0;
  Json switches = Json::array();  // noted since the last frame
  std::size_t next_event = 0;     // the result's events noted so far (they are listed as applied)
  std::vector<std::pair<double, bool>> reach_seen;  // (reached_at, settled) as last sent
  std::string last_visuals, last_barriers;
  std::vector<std::uint32_t> last_set;
  std::uint64_t last_sigma = 0;
  bool first = true;

  explicit Impl(const runtime::Runner& r) : runner(r), sp(r.spec()), planner(r.planner_config()) {}
};

FrameMaker::FrameMaker(const runtime::Runner& runner) : impl_(std::make_unique<Impl>(runner)) {}
FrameMaker::~FrameMaker() = default;

void FrameMaker::AfterTick(const runtime::Session& session) {
  Impl& m = *impl_;
  const auto& sw = session.result().switches;
  if (sw.size() == m.switches_seen) return;
  // A switch happened this tick: the planner's decision is this tick's.
  const task::Explanation x = session.planner().Explain();
  const task::Decision& d = session.planner().last_decision();
  const std::uint64_t sigma = session.planner().state().sigma_u;
  for (; m.switches_seen < sw.size(); ++m.switches_seen) {
    const int from = m.switches_seen == 0 ? -2 : sw[m.switches_seen - 1].second;
    const int to = sw[m.switches_seen].second;
    Json j = {{"t", sw[m.switches_seen].first},
              {"from", from == -2 ? Json(nullptr) : Json(BehaviourName(m.sp, from))},
              {"to", BehaviourName(m.sp, to)},
              {"reason", x.reason},
              {"status", task::PlanStatusName(d.status)},
              {"state", d.state},
              {"next_state", d.next_state},
              {"distance", d.distance},
              {"set", x.state_set},
              {"plan", x.plan},
              {"plan_loop_start", x.plan_loop_start},
              {"cube", x.edge_label}};
    Json seen = Json::array();
    for (std::size_t i = 0; i < m.sp.observations.size(); ++i)
      if ((sigma >> i) & 1) seen.push_back(m.sp.observations[i].name);
    j["sigma"] = seen;
    if (m.switches.size() < 256) m.switches.push_back(std::move(j));  // a frame's bound
  }
}

std::string FrameMaker::Frame(const runtime::Session& session, bool full, Notes* notes) {
  Impl& m = *impl_;
  const runtime::Snapshot s = session.Look();
  const automata::Automaton& a = m.runner.planner_config().automaton;
  Json j;
  j["t"] = Micro(s.t);  // k·1e-3 is a hair off the log period's multiples: 0.07 must read 0.07
  j["behaviour"] = BehaviourName(m.sp, s.behaviour);
  j["state"] = s.state;
  j["next_state"] = s.next_state;
  j["distance"] = s.distance;
  j["state_set"] = s.state_set;
  j["status"] =
      task::PlanStatusName(static_cast<task::PlanStatus>(std::clamp(s.plan_status, 0, 3)));
  j["sigma"] = Json::object();
  j["overrides"] = Json::object();
  for (std::size_t i = 0; i < m.sp.observations.size(); ++i) {
    j["sigma"][m.sp.observations[i].name] = ((s.sigma_u >> i) & 1) != 0;
    if ((s.override_mask >> i) & 1)
      j["overrides"][m.sp.observations[i].name] = ((s.sigma_u >> i) & 1) != 0;
  }
  j["q"] = Json::array();
  for (int i = 0; i < 7; ++i) j["q"].push_back(Micro(s.q[i]));
  j["x"] = Vec(s.x);
  j["x_ref_dot"] = Vec(s.x_ref_dot);
  j["target"] = Vec(s.target);
  // The arm as joint positions along the chain, and the tool.
  Json joints = Json::array();
  for (int i = 0; i <= 8; ++i) joints.push_back(Vec(m.panda.Frame(s.q, i).translation()));
  joints.push_back(Vec(s.x));
  j["joints"] = joints;
  j["barrier"] = std::isfinite(s.barrier) ? std::min(s.barrier, 1e9) : 1e9;
  j["stl_barrier"] = s.stl_barrier;
  j["lyapunov"] = s.lyapunov;  // the names of the CSV log and of Python (formats.md §7)
  j["eta"] = s.eta;
  j["speed"] = s.speed;
  j["contact_force"] = s.contact_force;
  j["person_distance"] = s.person_distance < 1e299 ? Json(s.person_distance) : Json(nullptr);
  j["f_cmd"] = Vec(s.command_force);
  j["R"] = Json::array();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) j["R"].push_back(Micro(s.rotation(r, c)));
  // The barriers' volumes, when they changed.
  Json volumes = Json::array();
  for (int i = 0; i < s.barrier_volumes; ++i) {
    const runtime::BarrierVolume& v = s.barrier_volume[static_cast<std::size_t>(i)];
    Json b = {{"name", std::string(v.name, strnlen(v.name, sizeof v.name))}, {"person", v.person}};
    switch (v.kind) {
      case runtime::BarrierVolume::Kind::kHalfSpace:
        b["kind"] = "half_space";
        b["n"] = Vec(v.a);
        b["d"] = Micro(v.radius);
        break;
      case runtime::BarrierVolume::Kind::kSphere:
        b["kind"] = "sphere";
        b["a"] = Vec(v.a);
        b["r"] = Micro(v.radius);
        break;
      case runtime::BarrierVolume::Kind::kCapsule:
        b["kind"] = "capsule";
        b["a"] = Vec(v.a);
        b["b"] = Vec(v.b);
        b["r"] = Micro(v.radius);
        break;
    }
    volumes.push_back(std::move(b));
  }
  std::string volumes_text = Dump(volumes);
  if (full || m.first || volumes_text != m.last_barriers) {
    j["barriers"] = std::move(volumes);
    m.last_barriers = std::move(volumes_text);
  }
  // The world's visuals, when they changed.
  const sim::Scene& scene = m.runner.scenario().scene;
  Json vis = Json::array();
  for (int i = 0; i < s.visuals; ++i) {
    const sim::WorldVisual& v = s.visual[static_cast<std::size_t>(i)];
    vis.push_back(
        {{"shape", ShapeName(v.shape)},
         {"role", RoleName(v.role)},
         {"held", v.held},
         {"name", sim::VisualName(scene, v)},
         {"p", Vec(v.position)},
         {"s", Vec(v.size)},
         {"axis", Vec(v.axis)},
         {"c", {Milli(v.rgba[0]), Milli(v.rgba[1]), Milli(v.rgba[2]), Milli(v.rgba[3])}}});
  }
  std::string vis_text = Dump(vis);
  if (full || m.first || vis_text != m.last_visuals) {
    j["visuals"] = std::move(vis);
    m.last_visuals = std::move(vis_text);
  }
  // The consistent state set, when it changed.
  const task::PlannerState& run = session.planner().state();
  std::vector<std::uint32_t> set;
  for (std::uint32_t q = 0; q < a.num_states(); ++q)
    if (q / 64 < run.set.size() && ((run.set[q / 64] >> (q % 64)) & 1)) set.push_back(q);
  if (full || m.first || set != m.last_set) {
    j["set"] = set;
    m.last_set = std::move(set);
  }
  // The plan from the committed state under σu (the lasso the planner follows: its
  // own walk, the same as `Explain`'s).
  Json plan = Json::array({s.state});
  std::size_t loop_start = 0;
  if (s.plan_status == static_cast<int>(task::PlanStatus::kOk) ||
      s.plan_status == static_cast<int>(task::PlanStatus::kHolding)) {
    const task::PlanWalk walk = m.planner.Walk(s.sigma_u, s.state, s.behaviour);
    for (const task::PlanStep& step : walk.steps) plan.push_back(step.next_state);
    loop_start = walk.loop_start;
  }
  j["plan"] = plan;
  j["plan_loop_start"] = loop_start;
  // The edges enabled under σu, when σu changed.
  if (full || m.first || s.sigma_u != m.last_sigma) {
    Json enabled = Json::array();
    for (std::uint32_t st = 0; st < a.num_states(); ++st)
      for (std::uint32_t e = 0; e < a.out(st).size(); ++e)
        if (m.planner.EdgeOptions(s.sigma_u, st, e) != 0) enabled.push_back({st, a.out(st)[e].dst});
    j["enabled"] = enabled;
    m.last_sigma = s.sigma_u;
  }
  // The notes: switches, events that happened, reaches that settled.
  Json switches = std::exchange(m.switches, Json::array());
  const runtime::RunResult& r = session.result();
  // The events as the loop applied them (scripted, random and live, in order); one that
  // changed nothing says why.
  Json events = Json::array();
  for (; m.next_event < r.events.size(); ++m.next_event) {
    const sim::WorldEvent& e = r.events[m.next_event];
    Json note = {{"t", e.t}, {"kind", sim::EventKindName(e.kind)}, {"text", runtime::EventText(e)}};
    if (m.next_event < r.event_effect.size() && r.event_effect[m.next_event] != nullptr)
      note["no_effect"] = r.event_effect[m.next_event];
    events.push_back(std::move(note));
  }
  m.reach_seen.resize(r.reaches.size(), {-2.0, false});
  Json reaches = Json::array();
  for (std::size_t i = 0; i < r.reaches.size(); ++i) {
    const runtime::ReachEpisode& e = r.reaches[i];
    const bool settled = e.reached_at >= 0 || e.interrupted || s.t > e.start + e.deadline;
    if (m.reach_seen[i].first == e.reached_at && m.reach_seen[i].second == settled) continue;
    m.reach_seen[i] = {e.reached_at, settled};
    reaches.push_back(ReachJson(m.sp, i, e));
  }
  if (notes) {
    for (Json& x : switches) notes->switches.push_back(Dump(x));
    for (Json& x : events) notes->events.push_back(Dump(x));
    for (Json& x : reaches) notes->reaches.push_back(Dump(x));
  } else {
    if (!switches.empty()) j["switches"] = std::move(switches);
    if (!events.empty()) j["events"] = std::move(events);
    if (!reaches.empty()) j["reaches"] = std::move(reaches);
  }
  m.first = false;
  return Dump(j);
}

std::string FrameMaker::Sample(const runtime::Session& session) const {
  const runtime::Snapshot s = session.Look();
  const Json j = {
      {"t", Micro(s.t)},
      {"behaviour", BehaviourName(impl_->sp, s.behaviour)},
      {"state", s.state},
      {"status",
       task::PlanStatusName(static_cast<task::PlanStatus>(std::clamp(s.plan_status, 0, 3)))},
      {"barrier", std::isfinite(s.barrier) ? std::min(s.barrier, 1e9) : 1e9},
      {"stl_barrier", s.stl_barrier},
      {"lyapunov", s.lyapunov},
      {"eta", s.eta},
      {"speed", s.speed},
      {"contact_force", s.contact_force},
      {"person_distance", s.person_distance < 1e299 ? Json(s.person_distance) : Json(nullptr)},
      {"x", Vec(s.x)},
      {"target", Vec(s.target)},
      {"f_cmd", Vec(s.command_force)}};
  return Dump(j);
}

// --- Recording ----------------------------------------------------------------------

runtime::RunResult RecordRun(runtime::Runner& runner, const std::string& path,
                             const runtime::RunOptions& options) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);
  std::ofstream out(path, std::ios::trunc | std::ios::binary);
  if (!out) throw std::runtime_error(path + ": cannot write file");
  out << "{\"rtlplan_recording\":" << kRecordingVersion << ",\"info\":" << InfoJson(runner)
      << "}\n";
  std::unique_ptr<runtime::Session> session = runner.Start(options);
  FrameMaker maker(runner);
  // One frame per log period, or fewer for a long run: at most kMaxWrittenFrames.
  const double duration = options.duration > 0 ? options.duration : runner.scenario().duration;
  const double period =
      std::max(options.log_every, duration / static_cast<double>(kMaxWrittenFrames));
  const long every = std::max(1L, std::lround(std::ceil(period / runtime::kLoopPeriod)));
  out << maker.Frame(*session, true) << "\n";
  long k = 0;
  while (!session->finished()) {
    session->Tick();
    maker.AfterTick(*session);
    if (++k % every == 0 || session->finished()) out << maker.Frame(*session, false) << "\n";
  }
  runtime::RunResult r = session->Finish();
  Json end;
  end["duration"] = r.duration;
  end["all_hold"] = r.all_hold();
  end["verdicts"] = Json::array();
  for (const runtime::Verdict& v : r.Verdicts())
    end["verdicts"].push_back({{"name", v.name}, {"holds", v.holds}, {"detail", v.detail}});
  end["reaches"] = Json::array();
  for (std::size_t i = 0; i < r.reaches.size(); ++i)
    end["reaches"].push_back(ReachJson(runner.spec(), i, r.reaches[i]));
  out << Dump(Json{{"end", end}}) << "\n";
  out.flush();
  if (!out) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  return r;
}

// --- Reading a recording back -------------------------------------------------------

namespace {

// Thrown inside the reader with the place of a mistake; turned into a diagnostic.
struct Mistake {
  int line = 0, column = 1;
  std::string message;
};

[[noreturn]] void Fail(int line, const std::string& message, int column = 1) {
  throw Mistake{line, column, message};
}

// A value for a message: a scalar as written, a list or an object by its kind (dumping
// those would recurse as deep as a hostile file nests them).
std::string Shown(const Json& v) {
  if (v.is_array()) return "a list";
  if (v.is_object()) return "an object";
  return v.dump();
}

// Checks and copies what the page reads from a recording; anything else is dropped. A
// mistake in a value is placed at the first occurrence of its key on the line.
class Checker {
 public:
  Checker(int line, std::string_view text) : line_(line), text_(text) {}

  [[noreturn]] void Fail(const std::string& message) const {
    const std::size_t at =
        key_ ? text_.find("\"" + std::string(key_) + "\"") : std::string_view::npos;
    throw Mistake{line_, at == std::string_view::npos ? 1 : static_cast<int>(at) + 1, message};
  }
  const Json& Field(const Json& o, const char* key, const char* where) const {
    if (!o.is_object()) Fail(std::string(where) + " must be a JSON object");
    const auto it = o.find(key);
    if (it == o.end()) Fail(std::string(where) + " has no '" + key + "'");
    key_ = key;
    return *it;
  }
  double Number(const Json& v, const std::string& what, double lo, double hi) const {
    if (!v.is_number()) Fail(what + " must be a number");
    const double x = v.get<double>();
    if (!std::isfinite(x) || x < lo || x > hi) {
      std::ostringstream s;
      s << what << " must be a finite number in [" << lo << ", " << hi << "], got " << Shown(v);
      Fail(s.str());
    }
    return x;
  }
  std::uint32_t Index(const Json& v, const std::string& what, std::uint32_t bound) const {
    if (!v.is_number_unsigned() || v.get<std::uint64_t>() >= bound)
      Fail(what + " must be a whole number below " + std::to_string(bound) + ", got " + Shown(v));
    return static_cast<std::uint32_t>(v.get<std::uint64_t>());
  }
  std::string Name(const Json& v, const std::string& what, std::size_t max = 4096) const {
    if (!v.is_string() || v.get_ref<const std::string&>().size() > max)
      Fail(what + " must be a string of at most " + std::to_string(max) + " bytes");
    return v.get<std::string>();
  }
  // A name from a closed list.
  std::string OneOf(const Json& v, const std::string& what,
                    const std::set<std::string>& names) const {
    const std::string n = Name(v, what, 128);
    if (!names.count(n)) Fail(what + " '" + n + "' is not one the header names");
    return n;
  }
  bool Bool(const Json& v, const std::string& what) const {
    if (!v.is_boolean()) Fail(what + " must be true or false");
    return v.get<bool>();
  }
  const Json& Array(const Json& v, const std::string& what, std::size_t max) const {
    if (!v.is_array() || v.size() > max)
      Fail(what + " must be a list of at most " + std::to_string(max) + " items");
    return v;
  }
  Json Point(const Json& v, const std::string& what, double bound = 1e6) const {
    if (!v.is_array() || v.size() != 3) Fail(what + " must be a list of 3 numbers");
    return Json::array({Number(v[0], what, -bound, bound), Number(v[1], what, -bound, bound),
                        Number(v[2], what, -bound, bound)});
  }

 private:
  int line_;
  std::string_view text_;
  mutable const char* key_ = nullptr;  // the last field looked up
};

// What the header told: the names and the automaton frames are checked against.
struct Header {
  std::uint32_t states = 0;
  std::uint32_t walk = 0;  // the longest plan: a walk visits each (state, behaviour running) once
  std::set<std::string> behaviours, observations, behaviours_and_hold;
};

const std::set<std::string>& Statuses() {
  static const std::set<std::string> s = [] {
    std::set<std::string> names;
    for (const task::PlanStatus p : task::kPlanStatuses) names.insert(task::PlanStatusName(p));
    return names;
  }();
  return s;
}
const std::set<std::string>& EventKinds() {
  static const std::set<std::string> s = [] {
    std::set<std::string> k;
    for (int i = 0; i < sim::kEventKindCount; ++i)
      k.insert(sim::EventKindName(static_cast<sim::WorldEvent::Kind>(i)));
    return k;
  }();
  return s;
}

// An edge label: a Boolean formula in Spot's syntax over the header's behaviours and
// observations (the page shows it and matches letters against it).
void CheckLabel(const Checker& c, const std::string& label, const Header& h) {
  const logic::ParseResult r = logic::Parse(label, {.source_name = "<label>"});
  if (!r.ok()) {
    const Diagnostic& d = r.diagnostics.front();
    c.Fail("an edge's label '" + label.substr(0, 80) + "' is not a formula (column " +
           std::to_string(d.location.column) + ": " + d.message + ")");
  }
  if (!r.formula.is_boolean())
    c.Fail("an edge's label '" + label.substr(0, 80) + "' is not a Boolean formula");
  for (const std::string& ap : logic::AtomicPropositions(r.formula)) {
    if (!h.behaviours.count(ap) && !h.observations.count(ap))
      c.Fail("an edge's label names '" + ap +
             "', neither a behaviour nor an observation of the "
             "header");
  }
}

Json CheckInfo(const Json& info, int line, std::string_view text, Header& h) {
  const Checker c(line, text);
  Json out;
  out["scenario"] = c.Name(c.Field(info, "scenario", "the info"), "the info's 'scenario'");
  out["world"] = c.Name(c.Field(info, "world", "the info"), "the info's 'world'");
  out["plant"] = c.Name(c.Field(info, "plant", "the info"), "the info's 'plant'", 64);
  out["duration"] =
      c.Number(c.Field(info, "duration", "the info"), "the info's 'duration'", 0, 3600);
  out["formula"] = c.Name(c.Field(info, "formula", "the info"), "the info's 'formula'", 1 << 20);
  out["observations"] = Json::array();
  for (const Json& o : c.Array(c.Field(info, "observations", "the info"), "'observations'", 64)) {
    const std::string name =
        c.Name(c.Field(o, "name", "an observation"), "an observation's name", 128);
    if (!h.observations.insert(name).second)
      c.Fail("the observation '" + name + "' is listed twice");
    out["observations"].push_back(
        {{"name", name},
         {"description", c.Name(c.Field(o, "description", "an observation"), "its description")}});
  }
  out["behaviours"] = Json::array();
  for (const Json& b : c.Array(c.Field(info, "behaviours", "the info"), "'behaviours'", 64)) {
    const std::string name = c.Name(c.Field(b, "name", "a behaviour"), "a behaviour's name", 128);
    const std::string kind = c.Name(c.Field(b, "kind", "a behaviour"), "a behaviour's kind", 16);
    if (kind != "reach" && kind != "motion" && kind != "hold")
      c.Fail("a behaviour's kind must be reach, motion or hold");
    if (name == "hold" || !h.behaviours.insert(name).second)
      c.Fail("the behaviour '" + name + "' is listed twice (or named hold)");
    Json beh = {{"name", name}, {"kind", kind}};
    // What it does (optional: older recordings lack it).
    for (const char* key : {"motion", "at", "target"})
      if (b.contains(key)) beh[key] = c.Name(c.Field(b, key, "a behaviour"), key, 128);
    if (b.contains("epsilon"))
      beh["epsilon"] =
          c.Number(c.Field(b, "epsilon", "a behaviour"), "a behaviour's epsilon", 0, 10);
    out["behaviours"].push_back(std::move(beh));
  }
  if (info.contains("workspace")) {  // optional, as above
    const Json& w = c.Field(info, "workspace", "the info");
    out["workspace"] = {{"min", c.Point(c.Field(w, "min", "the workspace"), "its min", 1e3)},
                        {"max", c.Point(c.Field(w, "max", "the workspace"), "its max", 1e3)}};
  }
  const Json& a = c.Field(info, "automaton", "the info");
  Json aut;
  h.states = static_cast<std::uint32_t>(
      c.Number(c.Field(a, "states", "the automaton"), "the automaton's 'states'", 1, 100000));
  aut["states"] = h.states;
  h.walk = h.states * static_cast<std::uint32_t>(h.behaviours.size() + 1);
  h.behaviours_and_hold = h.behaviours;
  h.behaviours_and_hold.insert("hold");
  aut["initial"] = c.Index(c.Field(a, "initial", "the automaton"), "the initial state", h.states);
  const Json& acc = c.Array(c.Field(a, "accepting", "the automaton"), "'accepting'", h.states);
  if (acc.size() != h.states) c.Fail("'accepting' must have one entry per state");
  aut["accepting"] = Json::array();
  for (const Json& v : acc) aut["accepting"].push_back(c.Bool(v, "an 'accepting' entry"));
  aut["edges"] = Json::array();
  for (const Json& e : c.Array(c.Field(a, "edges", "the automaton"), "'edges'", 1000000)) {
    const std::uint32_t from = c.Index(c.Field(e, "from", "an edge"), "an edge's 'from'", h.states);
    const std::uint32_t to = c.Index(c.Field(e, "to", "an edge"), "an edge's 'to'", h.states);
    const std::string label = c.Name(c.Field(e, "label", "an edge"), "an edge's label", 1 << 16);
    CheckLabel(c, label, h);
    aut["edges"].push_back({{"from", from}, {"to", to}, {"label", label}});
  }
  out["automaton"] = aut;
  // The scene's controls are the live page's: a recording carries them, the replay drops them.
  if (!c.Field(info, "scene", "the info").is_object())
    c.Fail("the info's 'scene' must be an object");
  return out;
}

Json StateList(const Checker& c, const Json& v, const std::string& what, const Header& h,
               std::size_t max) {
  Json out = Json::array();
  for (const Json& s : c.Array(v, what, max))
    out.push_back(c.Index(s, "a state of " + what, h.states));
  return out;
}

Json CheckReach(const Checker& c, const Json& r, const Header& h) {
  const std::string b = c.Name(c.Field(r, "behaviour", "a reach"), "a reach's behaviour", 128);
  if (!h.behaviours.count(b)) c.Fail("a reach's behaviour '" + b + "' is not one of the header's");
  const Json& md = c.Field(r, "min_distance", "a reach");
  Json out = {
      {"i", c.Number(c.Field(r, "i", "a reach"), "a reach's 'i'", 0, 1e6)},
      {"behaviour", b},
      {"target", c.Name(c.Field(r, "target", "a reach"), "a reach's target", 128)},
      {"start", c.Number(c.Field(r, "start", "a reach"), "a reach's start", 0, 4000)},
      {"deadline", c.Number(c.Field(r, "deadline", "a reach"), "a reach's deadline", 0, 4000)},
      {"epsilon", c.Number(c.Field(r, "epsilon", "a reach"), "a reach's epsilon", 0, 10)},
      {"reached_at",
       c.Number(c.Field(r, "reached_at", "a reach"), "a reach's reached_at", -1, 4000)},
      {"min_distance",
       md.is_null() ? Json(nullptr) : Json(c.Number(md, "a reach's min_distance", 0, 1e6))},
      {"interrupted", c.Bool(c.Field(r, "interrupted", "a reach"), "a reach's interrupted")},
      {"unfinished", c.Bool(c.Field(r, "unfinished", "a reach"), "a reach's unfinished")}};
  if (r.contains("angle_tolerance")) {  // full pose (optional: older recordings lack it)
    out["angle_tolerance"] = c.Number(r["angle_tolerance"], "a reach's angle_tolerance", 0, 3.15);
    const Json& ma = c.Field(r, "min_angle", "a reach");
    out["min_angle"] =
        ma.is_null() ? Json(nullptr) : Json(c.Number(ma, "a reach's min_angle", 0, 3.15));
  }
  return out;
}

Json CheckFrame(const Json& f, int line, std::string_view text, const Header& h, double& last_t) {
  const Checker c(line, text);
  Json out;
  const double t = c.Number(c.Field(f, "t", "a frame"), "'t'", 0, 4000);
  if (t < last_t) {
    std::ostringstream s;
    s << "'t' goes back in time (" << t << " s after " << last_t << " s)";
    c.Fail(s.str());
  }
  last_t = t;
  out["t"] = t;
  const std::string b = c.Name(c.Field(f, "behaviour", "a frame"), "'behaviour'", 128);
  if (b != "hold" && !h.behaviours.count(b))
    c.Fail("the behaviour '" + b + "' is not one of the header's");
  out["behaviour"] = b;
  out["state"] = c.Index(c.Field(f, "state", "a frame"), "'state'", h.states);
  out["next_state"] = c.Index(c.Field(f, "next_state", "a frame"), "'next_state'", h.states);
  out["distance"] = c.Number(c.Field(f, "distance", "a frame"), "'distance'", 0, 4294967295.0);
  out["state_set"] = c.Number(c.Field(f, "state_set", "a frame"), "'state_set'", 0, h.states);
  const std::string status = c.Name(c.Field(f, "status", "a frame"), "'status'", 16);
  if (!task::ParsePlanStatus(status))
    c.Fail("'status' must be " + task::PlanStatusNames() + ", got '" + status + "'");
  out["status"] = status;
  const Json& sigma = c.Field(f, "sigma", "a frame");
  if (!sigma.is_object() || sigma.size() != h.observations.size())
    c.Fail("'sigma' must give every observation of the header, true or false");
  out["sigma"] = Json::object();
  for (const std::string& o : h.observations)
    out["sigma"][o] = c.Bool(c.Field(sigma, o.c_str(), "'sigma'"), "'sigma'." + o);
  out["overrides"] = Json::object();
  const Json& q = c.Array(c.Field(f, "q", "a frame"), "'q'", 7);
  if (q.size() != 7) c.Fail("'q' must be a list of 7 joint angles");
  out["q"] = Json::array();
  for (const Json& v : q) out["q"].push_back(c.Number(v, "a joint angle", -10, 10));
  out["x"] = c.Point(c.Field(f, "x", "a frame"), "'x'", 100);
  out["x_ref_dot"] = c.Point(c.Field(f, "x_ref_dot", "a frame"), "'x_ref_dot'", 100);
  out["target"] = c.Point(c.Field(f, "target", "a frame"), "'target'");
  const Json& joints = c.Array(c.Field(f, "joints", "a frame"), "'joints'", 10);
  if (joints.size() != 10) c.Fail("'joints' must be a list of 10 points");
  out["joints"] = Json::array();
  for (const Json& p : joints) out["joints"].push_back(c.Point(p, "a joint's position", 100));
  out["barrier"] = c.Number(c.Field(f, "barrier", "a frame"), "'barrier'", -1e9, 1e9);
  out["stl_barrier"] = c.Number(c.Field(f, "stl_barrier", "a frame"), "'stl_barrier'", -1e9, 1e9);
  // Recordings made before the log's names were used everywhere say V and force.
  const char* v_key =
      f.is_object() && !f.contains("lyapunov") && f.contains("V") ? "V" : "lyapunov";
  out["lyapunov"] = c.Number(c.Field(f, v_key, "a frame"), "'lyapunov'", 0, 1e9);
  out["eta"] = c.Number(c.Field(f, "eta", "a frame"), "'eta'", -1e9, 1e9);
  out["speed"] = c.Number(c.Field(f, "speed", "a frame"), "'speed'", 0, 1e3);
  const char* f_key = f.is_object() && !f.contains("contact_force") && f.contains("force")
                          ? "force"
                          : "contact_force";
  out["contact_force"] = c.Number(c.Field(f, f_key, "a frame"), "'contact_force'", 0, 1e6);
  const Json& pd = c.Field(f, "person_distance", "a frame");
  out["person_distance"] =
      pd.is_null() ? Json(nullptr) : Json(c.Number(pd, "'person_distance'", -1e3, 1e6));
  // The tool's orientation, the commanded force and the barriers' volumes (optional:
  // older recordings lack them).
  if (f.contains("f_cmd")) out["f_cmd"] = c.Point(c.Field(f, "f_cmd", "a frame"), "'f_cmd'", 1e6);
  if (f.contains("R")) {
    const Json& r = c.Array(c.Field(f, "R", "a frame"), "'R'", 9);
    if (r.size() != 9) c.Fail("'R' must be a list of 9 numbers (a rotation, row by row)");
    out["R"] = Json::array();
    for (const Json& v : r) out["R"].push_back(c.Number(v, "an entry of 'R'", -1.001, 1.001));
  }
  if (f.contains("barriers")) {
    out["barriers"] = Json::array();
    for (const Json& bar : c.Array(f["barriers"], "'barriers'", 8)) {
      const std::string kind = c.Name(c.Field(bar, "kind", "a barrier"), "a barrier's kind", 16);
      Json v = {{"kind", kind},
                {"name", c.Name(c.Field(bar, "name", "a barrier"), "a barrier's name", 64)},
                {"person", c.Bool(c.Field(bar, "person", "a barrier"), "a barrier's 'person'")}};
      if (kind == "half_space") {
        v["n"] = c.Point(c.Field(bar, "n", "a half-space"), "a half-space's normal", 1.001);
        v["d"] = c.Number(c.Field(bar, "d", "a half-space"), "a half-space's offset", -1e3, 1e3);
      } else if (kind == "sphere" || kind == "capsule") {
        v["a"] = c.Point(c.Field(bar, "a", "a barrier"), "a barrier's centre or end", 1e3);
        if (kind == "capsule")
          v["b"] = c.Point(c.Field(bar, "b", "a capsule"), "a capsule's other end", 1e3);
        v["r"] = c.Number(c.Field(bar, "r", "a barrier"), "a barrier's radius", -1e3, 1e3);
      } else {
        c.Fail("a barrier's kind must be half_space, sphere or capsule, got '" + kind + "'");
      }
      out["barriers"].push_back(std::move(v));
    }
  }
  out["plan"] = StateList(c, c.Field(f, "plan", "a frame"), "'plan'", h, h.walk + 1);
  out["plan_loop_start"] =
      c.Number(c.Field(f, "plan_loop_start", "a frame"), "'plan_loop_start'", 0, h.walk);
  if (f.contains("visuals")) {
    out["visuals"] = Json::array();
    for (const Json& v : c.Array(f["visuals"], "'visuals'", sim::kMaxVisuals)) {
      const std::string shape = c.Name(c.Field(v, "shape", "a visual"), "a visual's shape", 16);
      const std::string role = c.Name(c.Field(v, "role", "a visual"), "a visual's role", 16);
      if (std::find_if(std::begin(kShapes), std::end(kShapes),
                       [&](const char* s) { return shape == s; }) == std::end(kShapes))
        c.Fail("a visual's shape must be box, disc, cylinder, capsule, patch or sphere, got '" +
               shape + "'");
      if (std::find_if(std::begin(kRoles), std::end(kRoles),
                       [&](const char* s) { return role == s; }) == std::end(kRoles))
        c.Fail("a visual's role must be body, stain, holdable or person, got '" + role + "'");
      const Json& col = c.Array(c.Field(v, "c", "a visual"), "a visual's colour", 4);
      if (col.size() != 4) c.Fail("a visual's colour must be 4 numbers (RGBA)");
      Json rgba = Json::array();
      for (const Json& x : col) rgba.push_back(c.Number(x, "a colour component", 0, 1));
      out["visuals"].push_back(
          {{"shape", shape},
           {"role", role},
           {"held", c.Bool(c.Field(v, "held", "a visual"), "a visual's 'held'")},
           {"name", c.Name(c.Field(v, "name", "a visual"), "a visual's name", 64)},
           {"p", c.Point(c.Field(v, "p", "a visual"), "a visual's position", 100)},
           {"s", c.Point(c.Field(v, "s", "a visual"), "a visual's size", 100)},
           {"axis", c.Point(c.Field(v, "axis", "a visual"), "a visual's axis", 2)},
           {"c", rgba}});
    }
  }
  if (f.contains("set")) out["set"] = StateList(c, f["set"], "'set'", h, h.states);
  if (f.contains("enabled")) {
    out["enabled"] = Json::array();
    for (const Json& e : c.Array(f["enabled"], "'enabled'", 1000000)) {
      if (!e.is_array() || e.size() != 2) c.Fail("an enabled edge must be [from, to]");
      out["enabled"].push_back({c.Index(e[0], "an enabled edge's 'from'", h.states),
                                c.Index(e[1], "an enabled edge's 'to'", h.states)});
    }
  }
  if (f.contains("switches")) {
    out["switches"] = Json::array();
    for (const Json& s : c.Array(f["switches"], "'switches'", 256)) {
      const Json& from = c.Field(s, "from", "a switch");
      const std::string to = c.Name(c.Field(s, "to", "a switch"), "a switch's 'to'", 128);
      if (to != "hold" && !h.behaviours.count(to))
        c.Fail("a switch to '" + to + "', not a behaviour of the header");
      Json seen = Json::array();
      for (const Json& o : c.Array(c.Field(s, "sigma", "a switch"), "a switch's 'sigma'", 64)) {
        const std::string name = c.Name(o, "an observation", 128);
        if (!h.observations.count(name))
          c.Fail("a switch names '" + name + "', not an observation of the header");
        seen.push_back(name);
      }
      out["switches"].push_back(
          {{"t", c.Number(c.Field(s, "t", "a switch"), "a switch's 't'", 0, 4000)},
           {"from", from.is_null()
                        ? Json(nullptr)
                        : Json(c.OneOf(from, "a switch's 'from'", h.behaviours_and_hold))},
           {"to", to},
           {"reason", c.Name(c.Field(s, "reason", "a switch"), "a switch's reason", 1 << 16)},
           {"status", c.OneOf(c.Field(s, "status", "a switch"), "a switch's status", Statuses())},
           {"state", c.Index(c.Field(s, "state", "a switch"), "a switch's state", h.states)},
           {"next_state",
            c.Index(c.Field(s, "next_state", "a switch"), "a switch's next state", h.states)},
           {"distance",
            c.Number(c.Field(s, "distance", "a switch"), "a switch's distance", 0, 4294967295.0)},
           {"set", StateList(c, c.Field(s, "set", "a switch"), "a switch's 'set'", h, h.states)},
           {"plan",
            StateList(c, c.Field(s, "plan", "a switch"), "a switch's 'plan'", h, h.walk + 1)},
           {"plan_loop_start", c.Number(c.Field(s, "plan_loop_start", "a switch"),
                                        "a switch's 'plan_loop_start'", 0, h.states)},
           {"cube", c.Name(c.Field(s, "cube", "a switch"), "a switch's cube", 1 << 16)},
           {"sigma", seen}});
    }
  }
  if (f.contains("events")) {
    out["events"] = Json::array();
    for (const Json& e : c.Array(f["events"], "'events'", 10000)) {
      Json event = {
          {"t", c.Number(c.Field(e, "t", "an event"), "an event's 't'", 0, 4000)},
          {"kind", c.OneOf(c.Field(e, "kind", "an event"), "an event's kind", EventKinds())},
          {"text", c.Name(c.Field(e, "text", "an event"), "an event's text", 1024)}};
      if (e.is_object() && e.contains("no_effect"))
        event["no_effect"] = c.Name(e["no_effect"], "an event's 'no_effect'", 256);
      out["events"].push_back(std::move(event));
    }
  }
  if (f.contains("reaches")) {
    out["reaches"] = Json::array();
    for (const Json& r : c.Array(f["reaches"], "'reaches'", 1024))
      out["reaches"].push_back(CheckReach(c, r, h));
  }
  return out;
}

Json CheckEnd(const Json& e, int line, std::string_view text, const Header& h) {
  const Checker c(line, text);
  Json out;
  out["duration"] = c.Number(c.Field(e, "duration", "the end"), "the end's 'duration'", 0, 4000);
  out["all_hold"] = c.Bool(c.Field(e, "all_hold", "the end"), "'all_hold'");
  out["verdicts"] = Json::array();
  for (const Json& v : c.Array(c.Field(e, "verdicts", "the end"), "'verdicts'", 64))
    out["verdicts"].push_back(
        {{"name", c.Name(c.Field(v, "name", "a verdict"), "a verdict's name", 256)},
         {"holds", c.Bool(c.Field(v, "holds", "a verdict"), "a verdict's 'holds'")},
         {"detail", c.Name(c.Field(v, "detail", "a verdict"), "a verdict's detail", 1 << 16)}});
  out["reaches"] = Json::array();
  for (const Json& r : c.Array(c.Field(e, "reaches", "the end"), "the end's 'reaches'", 1024))
    out["reaches"].push_back(CheckReach(c, r, h));
  return out;
}

}  // namespace

Result<Recording> ParseRecording(std::string_view text, const std::string& source) {
  auto failure = [&](int line, int column, const std::string& message) {
    Diagnostic d;
    d.source = source;
    d.location = {line, column};
    d.message = message;
    return Result<Recording>::Failure({d});
  };
  if (text.size() > kMaxRecordingBytes)
    return failure(0, 0,
                   "a recording is at most " + std::to_string(kMaxRecordingBytes >> 20) + " MiB");
  // More lines than a recording may have frames (and its header and end line) are refused
  // before any is parsed: counting them is cheap, parsing 200,000 frames is not.
  {
    std::size_t lines = 0, at = 0;
    while (at < text.size()) {
      std::size_t eol = text.find('\n', at);
      if (eol == std::string_view::npos) eol = text.size();
      if (text.substr(at, eol - at).find_first_not_of(" \t\r") != std::string_view::npos &&
          ++lines > kMaxRecordingFrames + 2) {
        return failure(static_cast<int>(LocationOf(text, at).line), 1,
                       "a recording holds at most " + std::to_string(kMaxRecordingFrames) +
                           " frames (and its header and end line): this line is one too many");
      }
      at = eol + 1;
    }
  }
  Recording rec;
  rec.path = source;
  Header h;
  std::string out;  // the page's JSON, built as the lines are checked
  int n = 0;
  double last_t = 0;
  bool have_end = false;
  try {
    std::size_t at = 0;
    while (at < text.size()) {
      std::size_t eol = text.find('\n', at);
      if (eol == std::string_view::npos) eol = text.size();
      std::string_view line = text.substr(at, eol - at);
      at = eol + 1;
      ++n;
      if (line.size() > kMaxRecordingLine)
        Fail(n, "a line is at most " + std::to_string(kMaxRecordingLine >> 20) + " MiB");
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
      if (line.find_first_not_of(" \t") == std::string_view::npos) {
        if (n == 1) Fail(n, "the first line must be the recording's header");
        continue;
      }
      if (have_end) Fail(n, "nothing may follow the end line");
      Json j;
      try {
        j = Json::parse(line);
        // (nlohmann keeps the last of two equal keys.)
        if (const std::optional<DuplicateKey> twice = FindDuplicateKey(line))
          Fail(n, "the key '" + twice->key + "' is given twice in one object",
               static_cast<int>(twice->offset) + 1);
      } catch (const Json::parse_error& e) {
        // nlohmann counts bytes from 1 and names the byte after the mistake.
        const std::string what = e.what();
        const std::size_t where = what.find("syntax error");
        Fail(n, "not JSON: " + (where == std::string::npos ? what : what.substr(where)),
             static_cast<int>(std::clamp<std::size_t>(e.byte, 1, line.size() + 1)));
      } catch (const Json::exception& e) {
        Fail(n, std::string("not JSON: ") + e.what());
      }
      if (n == 1) {
        if (!j.is_object() || !j.contains("rtlplan_recording"))
          Fail(n,
               "not an rtlplan recording: the first line must be {\"rtlplan_recording\": 1, "
               "\"info\": {...}} "
               "(write one with rtlplan run --log FILE --format jsonl)");
        if (j["rtlplan_recording"] != kRecordingVersion)
          Fail(n, "this build reads recordings of version " + std::to_string(kRecordingVersion) +
                      ", not " + Shown(j["rtlplan_recording"]));
        out = "{\"info\":" +
              Dump(CheckInfo(Checker(n, line).Field(j, "info", "the header"), n, line, h)) +
              ",\"frames\":[";
        continue;
      }
      if (j.is_object() && j.contains("end")) {
        if (rec.frames == 0) Fail(n, "the recording has no frames before its end line");
        out += "],\"end\":" + Dump(CheckEnd(j["end"], n, line, h));
        have_end = true;
        continue;
      }
      if (rec.frames == kMaxRecordingFrames)
        Fail(n, "a recording holds at most " + std::to_string(kMaxRecordingFrames) + " frames");
      const Json f = CheckFrame(j, n, line, h, last_t);
      if (rec.frames == 0 &&
          (!f.contains("visuals") || !f.contains("set") || !f.contains("enabled")))
        Fail(n, "the first frame must be whole (with 'visuals', 'set' and 'enabled')");
      if (rec.frames > 0) out += ",";
      out += Dump(f);
      ++rec.frames;
      rec.duration = last_t;
    }
  } catch (const Mistake& m) {
    return failure(m.line, m.column, m.message);
  }
  if (n == 0) return failure(1, 1, "the recording is empty");
  if (rec.frames == 0) return failure(n, 1, "the recording has no frames");
  if (!have_end) out += "],\"end\":null";  // a run cut short: replayable, without verdicts
  out += ",\"path\":" + Dump(Json(source)) + "}";
  rec.json = std::move(out);
  return rec;
}

Result<Recording> ReadRecording(const std::string& path) {
  // Only a regular file, never a FIFO or a device, and at most kMaxRecordingBytes.
  std::string text;
  std::vector<Diagnostic> diagnostics;
  if (!ReadFileBounded(path, kMaxRecordingBytes, text, diagnostics, "the recording"))
    return Result<Recording>::Failure(std::move(diagnostics));
  return ParseRecording(text, path);
}

}  // namespace rtlplan::runtime
