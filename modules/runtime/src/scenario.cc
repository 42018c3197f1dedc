#include "rtlplan/runtime/scenario.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <random>

#include "rtlplan/core/file.h"
#include "rtlplan/ds/motion_model.h"
#include "rtlplan/runtime/events.h"
#include "rtlplan/runtime/scene_file.h"
#include "rtlplan/sim/scene_world.h"
#include "rtlplan/yaml/yaml.h"

namespace rtlplan::runtime {

namespace {

namespace fs = std::filesystem;

std::string Resolve(const std::string& scenario_path, const std::string& relative) {
  const fs::path p(relative);
  if (p.is_absolute()) return relative;
  return (fs::path(scenario_path).parent_path() / p).lexically_normal().string();
}

// An event's fields in a YAML mapping, with errors placed at their keys.
class YamlEventFields final : public EventFields {
 public:
  YamlEventFields(yaml::YamlReader& y, const YAML::Node& map) : y_(y), map_(map) {}
  std::vector<std::string> Keys() const override {
    std::vector<std::string> out;
    for (const auto& kv : map_) out.push_back(y_.Key(kv.first));
    return out;
  }
  bool Has(const std::string& key) const override { return static_cast<bool>(map_[key]); }
  std::optional<std::string> String(const std::string& key) override {
    return y_.String(map_[key], key);
  }
  std::optional<double> Number(const std::string& key, double lo, double hi) override {
    return y_.Number(map_[key], key, lo, hi);
  }
  std::optional<std::vector<double>> Numbers(const std::string& key, std::size_t size, double lo,
                                             double hi) override {
    return y_.Numbers(map_[key], key, size, lo, hi);
  }
  std::optional<bool> Bool(const std::string& key) override { return y_.Bool(map_[key], key); }
  void Error(const std::string& key, const std::string& message) override {
    for (const auto& kv : map_) {
      if (y_.Key(kv.first) == key) {
        y_.Error(kv.first.Mark(), message);
        return;
      }
    }
    y_.Error(map_.Mark(), message);
  }

 private:
  yaml::YamlReader& y_;
  const YAML::Node& map_;
};

}  // namespace

std::vector<sim::WorldEvent> DrawRandomEvents(const RandomEvents& r, const sim::Scene& scene,
                                              double duration) {
  constexpr double kApart = 1.0;  // s: random changes of one choice or flag, at least
  std::mt19937_64 rng(r.seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const sim::RandomKinds& k = scene.random;
  auto in = [&](const double range[2]) { return range[0] + (range[1] - range[0]) * u(rng); };
  std::vector<sim::WorldEvent> out;
  // Times leave the first 5 % and the last 25 % of the episode alone, so that what
  // happens can be dealt with before the end (the verdicts judge the whole run).
  auto time = [&] { return duration * (0.05 + 0.7 * u(rng)); };
  const int wipe = scene.BodyIndex(k.stain_on);
  for (int i = 0; i < r.stain && wipe >= 0; ++i) {
    const sim::Shape& s = scene.bodies[static_cast<std::size_t>(wipe)].shape;
    sim::WorldEvent e;
    e.kind = sim::WorldEvent::Kind::kStain;
    e.name = k.stain_on;
    e.t = time();
    e.radius = in(k.stain_radius);
    const double hx = std::max(0.0, s.half.x() - e.radius - k.stain_inset);
    const double hy = std::max(0.0, s.half.y() - e.radius - k.stain_inset);
    e.position =
        Vec3(s.center.x() - hx + 2 * hx * u(rng), s.center.y() - hy + 2 * hy * u(rng), 0.0);
    out.push_back(e);
  }
  for (int i = 0; i < r.drop && scene.HoldableIndex(k.drop) >= 0; ++i) {
    sim::WorldEvent e;
    e.kind = sim::WorldEvent::Kind::kDrop;
    e.name = k.drop;
    e.t = time();
    out.push_back(e);
  }
  for (int i = 0; i < r.push; ++i) {
    sim::WorldEvent e;
    e.kind = sim::WorldEvent::Kind::kPush;
    e.t = time();
    const double angle = 2 * M_PI * u(rng);
    const double f = in(k.push_force);
    e.force = Vec3(f * std::cos(angle), f * std::sin(angle), in(k.push_up));
    e.duration = in(k.push_duration);
    out.push_back(e);
  }
  // A changed mind is at least kApart after the last one (a user does not choose twice in
  // 20 ms; two draws that close would make the robot switch there and straight back).
  const int choice = scene.ChoiceIndex(k.choose);
  const std::size_t first_choice = out.size();
  for (int i = 0; i < r.choose && choice >= 0; ++i) {
    const auto& options = scene.choices[static_cast<std::size_t>(choice)].options;
    sim::WorldEvent e;
    e.kind = sim::WorldEvent::Kind::kChoose;
    e.name = k.choose;
    e.t = time();
    e.value =
        options[std::min(options.size() - 1, static_cast<std::size_t>(u(rng) * options.size()))];
    out.push_back(e);
  }
  std::sort(out.begin() + static_cast<std::ptrdiff_t>(first_choice), out.end(),
            [](const auto& a, const auto& b) { return a.t < b.t; });
  for (std::size_t i = first_choice + 1; i < out.size(); ++i) {
    out[i].t = std::max(out[i].t, out[i - 1].t + kApart);
    if (out[i].t > duration - kApart) {  // no room left before the end: drawn, not held
      out.resize(i);
      break;
    }
  }
  // A flag's random raisings: each held for a time drawn from `hold`; raisings that overlap,
  // or come within kApart of the last one's end, are one (so that no clear falls 20 ms
  // before the next raising: the world does not flicker).
  for (const sim::RandomKinds::Set& set : k.sets) {
    std::vector<std::pair<double, double>> up;  // [set, clear) (clear < 0: never)
    for (int i = 0; i < r.set && scene.FlagIndex(set.flag) >= 0; ++i) {
      const double on = time();
      up.emplace_back(on, set.hold[0] < 0 ? -1.0 : std::min(duration, on + in(set.hold)));
    }
    std::sort(up.begin(), up.end());
    for (std::size_t i = 0; i < up.size(); ++i) {
      auto [on, off] = up[i];
      while (off >= 0 && i + 1 < up.size() && up[i + 1].first <= off + kApart) {
        off = up[i + 1].second < 0 ? off : std::max(off, up[i + 1].second);
        ++i;
      }
      sim::WorldEvent e;
      e.kind = sim::WorldEvent::Kind::kSet;
      e.name = set.flag;
      e.t = on;
      out.push_back(e);
      if (off < 0) continue;  // lowered by the robot, not by the schedule
      e.t = off;
      e.flag = false;
      out.push_back(e);
    }
  }
  for (int i = 0; i < r.enter && scene.PersonIndex(k.enter) >= 0; ++i) {
    sim::WorldEvent e;
    e.kind = sim::WorldEvent::Kind::kEnter;
    e.name = k.enter;
    e.t = time();
    out.push_back(e);
    if (k.stay[0] < 0) continue;  // they leave once served
    e.kind = sim::WorldEvent::Kind::kLeave;
    e.t = std::min(duration, e.t + in(k.stay));
    out.push_back(e);
  }
  for (const sim::RandomKinds::Move& mv : k.moves) {
    for (int i = 0; i < r.move; ++i) {
      sim::WorldEvent e;
      e.kind = sim::WorldEvent::Kind::kMove;
      e.name = mv.body;
      e.t = time();
      for (int a = 0; a < 3; ++a) e.position[a] = mv.min[a] + (mv.max[a] - mv.min[a]) * u(rng);
      e.duration = in(mv.duration);
      out.push_back(e);
    }
  }
  for (int i = 0; i < r.dry && scene.TimerIndex(k.expire) >= 0; ++i) {
    sim::WorldEvent e;
    e.kind = sim::WorldEvent::Kind::kDry;
    e.name = k.expire;
    e.t = time();
    out.push_back(e);
  }
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.t < b.t; });
  return out;
}

void DrawEvents(Scenario& sc) {
  sc.events = sc.scripted;
  for (auto& e : DrawRandomEvents(sc.random, sc.scene, sc.duration))
    sc.events.push_back(std::move(e));
  std::stable_sort(sc.events.begin(), sc.events.end(),
                   [](const auto& a, const auto& b) { return a.t < b.t; });
}

namespace {

std::string FormatNumber(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

// A number with an optional unit after it ("2/s", "0.2 s", "200 ms"): the unit's factor
// applied, within [lo, hi] in the first unit's terms.
std::optional<double> WithUnit(yaml::YamlReader& y, const YAML::Node& n, const char* what,
                               std::initializer_list<std::pair<std::string_view, double>> units,
                               double lo, double hi) {
  if (!n.IsScalar()) {
    y.Error(n.Mark(), std::string("'") + what + "' is a number");
    return std::nullopt;
  }
  std::string text = n.Scalar();
  double factor = 1.0;
  for (const auto& [unit, f] : units) {
    if (text.size() > unit.size() &&
        text.compare(text.size() - unit.size(), unit.size(), unit) == 0) {
      text.resize(text.size() - unit.size());
      factor = f;
      break;
    }
  }
  while (!text.empty() && text.back() == ' ') text.pop_back();
  char* end = nullptr;
  const double v = text.empty() ? NAN : std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v)) {
    std::string names;
    for (const auto& u : units) names += (names.empty() ? "" : ", ") + std::string(u.first);
    y.Error(n.Mark(), std::string("'") + what + "' is a number, optionally with its unit (" +
                          names + "): got '" + n.Scalar() + "'");
    return std::nullopt;
  }
  const double value = v * factor;
  if (!(value >= lo && value <= hi)) {
    y.Error(n.Mark(), std::string("'") + what + "' must be within [" + FormatNumber(lo) + ", " +
                          FormatNumber(hi) + "] (got " + n.Scalar() + ")");
    return std::nullopt;
  }
  return value;
}

// limits: {switch_rate: 6/s, dwell: 0.1 s, pushed_barriers: report | judge}
void ReadLimits(yaml::YamlReader& y, const YAML::Node& n, RunLimits& limits) {
  if (!n.IsMap()) {
    y.Error(n.Mark(),
            "'limits' is a mapping: {switch_rate: N/s, dwell: S s, pushed_barriers: report | "
            "judge, stuck: S s}");
    return;
  }
  y.CheckKeys(n, {"switch_rate", "dwell", "pushed_barriers", "stuck"}, "'limits'");
  if (n["stuck"]) {
    if (const auto v = WithUnit(y, n["stuck"], "stuck", {{"ms", 1e-3}, {"s", 1.0}}, 0.01, 3600.0))
      limits.stuck_after = *v;
  }
  if (n["switch_rate"]) {
    if (const auto v = WithUnit(y, n["switch_rate"], "switch_rate",
                                {{"/s", 1.0}, {"/min", 1.0 / 60}}, 0.0, 1000.0))
      limits.switch_rate = *v;
  }
  if (n["dwell"]) {
    if (const auto v = WithUnit(y, n["dwell"], "dwell", {{"ms", 1e-3}, {"s", 1.0}}, 0.0, 3600.0))
      limits.dwell = *v;
  }
  if (n["pushed_barriers"]) {
    const std::string v = y.Name(n["pushed_barriers"], "pushed_barriers").value_or("");
    if (v == "judge" || v == "report") {
      limits.judge_pushed = v == "judge";
    } else if (!v.empty()) {
      y.Error(n["pushed_barriers"].Mark(),
              "'pushed_barriers' is report (a push's violations are reported, not judged) or "
              "judge (they fail \"safety barriers\" too): got '" +
                  v + "'");
    }
  }
}

// A ROS name as the bridge can use it without a node: absolute, of letters, digits, _ and
// /, no empty or digit-led token, no ~ or {} substitution (docs/bridge.md §2).
std::string TopicProblem(const std::string& t) {
  if (t.empty() || t[0] != '/') return "must be an absolute ROS name (start with '/')";
  if (t.size() == 1) return "must name a topic, not '/' alone";
  if (t.size() > BridgeSettings::kMaxTopic)
    return "is longer than " + std::to_string(BridgeSettings::kMaxTopic) + " bytes";
  if (t.size() > 1 && t.back() == '/') return "must not end with '/'";
  bool token_start = true;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const char c = t[i];
    if (c == '/') {
      if (token_start && i > 0) return "has an empty token ('//')";
      token_start = true;
      continue;
    }
    const bool ok =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
    if (!ok)
      return std::string("holds '") + (c == '~' || c == '{' ? std::string(1, c) : "a character") +
             "', which a ROS name may not (letters, digits, _ and / only; no substitution)";
    if (token_start && c >= '0' && c <= '9') return "has a token that starts with a digit";
    token_start = false;
  }
  return "";
}

// bridge: {domain: 0, discovery: localhost, state_timeout: 50 ms, command: twist, topics: {...}}
void ReadBridge(yaml::YamlReader& y, const YAML::Node& n, BridgeSettings& b) {
  b.where = y.Where(n.Mark());
  if (!n.IsMap()) {
    y.Error(n.Mark(),
            "'bridge' is a mapping: {domain: N, discovery: localhost | network, state_timeout: "
            "50 ms, command: twist | pose, topics: {...}, qos: {...}}");
    return;
  }
  y.CheckKeys(n,
              {"domain", "discovery", "state_timeout", "startup_timeout", "command", "topics",
               "qos", "frame_id", "joint_prefix"},
              "'bridge'");
  if (n["domain"]) {
    if (const auto d = y.Integer(n["domain"], "domain", 0, BridgeSettings::kMaxDomain))
      b.domain = static_cast<int>(*d);
  }
  if (n["discovery"]) {
    const std::string v = y.Name(n["discovery"], "discovery").value_or("");
    if (v == "localhost" || v == "network") {
      b.localhost = v == "localhost";
    } else if (!v.empty()) {
      y.Error(n["discovery"].Mark(),
              "'discovery' is localhost (multicast off, 127.0.0.1 the only peer, as ROS 2's "
              "ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST) or network (Cyclone DDS's own "
              "configuration: CYCLONEDDS_URI, multicast): got '" +
                  v + "'");
    }
  }
  if (n["state_timeout"]) {
    if (const auto v = WithUnit(y, n["state_timeout"], "state_timeout", {{"ms", 1e-3}, {"s", 1.0}},
                                1e-3, 10.0))
      b.state_timeout = *v;
  }
  if (n["startup_timeout"]) {
    if (const auto v = WithUnit(y, n["startup_timeout"], "startup_timeout",
                                {{"ms", 1e-3}, {"s", 1.0}}, 0.01, 600.0))
      b.startup_timeout = *v;
  }
  if (n["command"]) {
    const std::string v = y.Name(n["command"], "command").value_or("");
    if (v == "twist" || v == "pose") {
      b.command = v == "twist" ? BridgeSettings::Command::kTwist : BridgeSettings::Command::kPose;
    } else if (!v.empty()) {
      y.Error(n["command"].Mark(),
              "'command' is twist (geometry_msgs/TwistStamped, as MoveIt Servo reads) or pose (a "
              "target geometry_msgs/PoseStamped): got '" +
                  v + "'");
    }
  }
  for (const char* key : {"frame_id", "joint_prefix"}) {
    if (!n[key]) continue;
    const std::optional<std::string> v = y.Name(n[key], key);
    if (!v) continue;
    const bool ok = v->size() <= 64 && std::all_of(v->begin(), v->end(), [](char c) {
                      return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '/';
                    });
    if (!ok) {
      y.Error(n[key].Mark(), std::string("'") + key +
                                 "' is a frame or joint name: at most 64 letters, digits, _ or /");
      continue;
    }
    (std::string_view(key) == "frame_id" ? b.frame_id : b.joint_prefix) = *v;
  }
  if (const YAML::Node t = n["topics"]) {
    if (!t.IsMap()) {
      y.Error(t.Mark(), "'topics' is a mapping of ROS topic names: {pose: /..., twist: /..., ...}");
    } else {
      const std::pair<const char*, std::string*> topics[] = {{"pose", &b.pose_topic},
                                                             {"joints", &b.joints_topic},
                                                             {"wrench", &b.wrench_topic},
                                                             {"twist", &b.twist_topic},
                                                             {"target_pose", &b.target_pose_topic},
                                                             {"observations", &b.observations},
                                                             {"events", &b.events},
                                                             {"status", &b.status}};
      y.CheckKeys(
          t,
          {"pose", "joints", "wrench", "twist", "target_pose", "observations", "events", "status"},
          "'topics'");
      for (const auto& [key, out] : topics) {
        if (!t[key]) continue;
        const std::optional<std::string> v = y.String(t[key], key);
        if (!v) continue;
        const bool optional =
            std::string_view(key) == "joints" || std::string_view(key) == "wrench";
        if (v->empty() && optional) {
          *out = "";
          continue;
        }
        if (const std::string why = TopicProblem(*v); !why.empty()) {
          y.Error(t[key].Mark(), std::string("topic '") + key + "' " + why + ": got '" + *v + "'" +
                                     (optional ? " (\"\" reads none)" : ""));
          continue;
        }
        *out = *v;
      }
    }
  }
  if (const YAML::Node q = n["qos"]) {
    if (!q.IsMap()) {
      y.Error(q.Mark(), "'qos' is a mapping: {state: best_effort | reliable, command: ...}");
    } else {
      y.CheckKeys(q, {"state", "command"}, "'qos'");
      for (const char* key : {"state", "command"}) {
        if (!q[key]) continue;
        const std::string v = y.Name(q[key], key).value_or("");
        if (v != "reliable" && v != "best_effort") {
          if (!v.empty())
            y.Error(q[key].Mark(),
                    std::string("'") + key + "' is reliable or best_effort: got '" + v + "'");
          continue;
        }
        (std::string_view(key) == "state" ? b.state_reliable : b.command_reliable) =
            v == "reliable";
      }
    }
  }
}

}  // namespace

namespace {

constexpr int kMaxBaseDepth = 4;

Result<Scenario> LoadScenarioAt(std::string_view yaml, const std::string& path,
                                const std::vector<yaml::YamlOverride>& overrides, int depth);

// A scenario written as another one with values set: `base: FILE` and `set: {KEY.PATH:
// VALUE}`, the overrides `rtlplan run --set` takes (those from outside applied after).
Result<Scenario> LoadDerived(yaml::YamlReader& y, const YAML::Node& root, const std::string& path,
                             const std::vector<yaml::YamlOverride>& outside, int depth) {
  y.CheckKeys(root, {"name", "base", "set"}, "a scenario with 'base' (name and set go with it)");
  const std::optional<std::string> base = y.String(root["base"], "base");
  std::vector<yaml::YamlOverride> all;
  if (const YAML::Node set = root["set"]; set && !set.IsNull()) {
    if (!set.IsMap()) {
      y.Error(set.Mark(), "'set' maps KEY.PATH to a value (random.seed: 3, scene:...: 0.1)");
    } else {
      for (const auto& kv : set) {
        const std::string key = y.Key(kv.first);
        YAML::Emitter e;
        e << YAML::Flow << kv.second;
        std::vector<Diagnostic> bad;
        if (auto o = yaml::ParseOverride(key + "=" + e.c_str(), bad)) {
          all.push_back(std::move(*o));
        } else if (!bad.empty()) {
          y.Error(kv.first.Mark(), bad.front().message);
        }
      }
    }
  }
  for (const yaml::YamlOverride& o : outside) all.push_back(o);
  if (all.size() > yaml::YamlOverride::kMaxCount)
    y.Error(root.Mark(), std::to_string(all.size()) + " overrides; at most " +
                             std::to_string(yaml::YamlOverride::kMaxCount) + " are taken");
  if (depth >= kMaxBaseDepth)
    y.Error(root["base"].Mark(), "a base names a base more than " + std::to_string(kMaxBaseDepth) +
                                     " times (a loop of files?)");
  std::string file;
  if (base) {
    file = Resolve(path, *base);
    if (const std::string problem = FileProblem(file); !problem.empty())
      y.Error(root["base"].Mark(), "base scenario '" + file + "': " + FileProblemSentence(problem));
  }
  if (!base || y.has_errors()) return Result<Scenario>::Failure(y.TakeDiagnostics());
  std::string text;
  std::vector<Diagnostic> diags = y.TakeDiagnostics();
  if (!yaml::ReadTextFile(file, text, diags)) return Result<Scenario>::Failure(std::move(diags));
  Result<Scenario> r = LoadScenarioAt(text, file, all, depth + 1);
  for (const Diagnostic& d : r.diagnostics()) diags.push_back(d);
  if (!r.ok()) return Result<Scenario>::Failure(std::move(diags));
  Scenario sc = std::move(r).value();
  sc.source = path;
  if (root["name"]) sc.name = y.String(root["name"], "name").value_or(sc.name);
  return Result<Scenario>(std::move(sc), std::move(diags));
}

}  // namespace

Result<Scenario> LoadScenario(std::string_view yaml, const std::string& path,
                              const std::vector<yaml::YamlOverride>& overrides) {
  return LoadScenarioAt(yaml, path, overrides, 0);
}

namespace {

Result<Scenario> LoadScenarioAt(std::string_view yaml, const std::string& path,
                                const std::vector<yaml::YamlOverride>& overrides, int depth) {
  {
    // A scenario made of another (base: FILE): the overrides are passed on, not applied here.
    yaml::YamlReader probe(yaml, path);
    const std::optional<YAML::Node> doc = probe.Load();
    if (doc && doc->IsMap() && (*doc)["base"])
      return LoadDerived(probe, *doc, path, overrides, depth);
  }
  yaml::YamlReader y(yaml, path);
  Scenario sc;
  sc.source = path;
  if (overrides.size() > yaml::YamlOverride::kMaxCount) {
    y.Add(SourceLocation{}, Severity::kError,
          std::to_string(overrides.size()) + " overrides; at most " +
              std::to_string(yaml::YamlOverride::kMaxCount) + " are taken");
    return Result<Scenario>::Failure(y.TakeDiagnostics());
  }
  sc.overrides = overrides;
  y.SetOverrides(overrides, yaml::YamlOverride::File::kScenario);
  const std::optional<YAML::Node> loaded = y.Load();
  if (!loaded) return Result<Scenario>::Failure(y.TakeDiagnostics());
  const YAML::Node& root = *loaded;
  if (!root.IsMap()) {
    y.Error(root.Mark(),
            "a scenario is a mapping (spec, scene, plant, duration, motions, events, ...)");
    return Result<Scenario>::Failure(y.TakeDiagnostics());
  }
  if (root["world"]) {
    y.Error(root["world"].Mark(),
            "'world' is gone: the world is a scene file now (scene: FILE; see "
            "examples/whiteboard/scene.yaml)");
  }
  y.CheckKeys(root,
              {"name", "spec", "scene", "world", "plant", "duration", "start", "motions", "press",
               "events", "random", "limits", "bridge"},
              "the scenario");
  YAML::Node events;
  bool have_events = false, have_spec = false, have_scene = false;
  std::vector<Diagnostic> scene_problems;
  const control::PandaLimits limits = control::PandaDefaultLimits();
  for (const auto& kv : root) {
    const std::string key = y.Key(kv.first);
    const YAML::Node& v = kv.second;
    if (key == "name") {
      sc.name = y.String(v, "name").value_or("");
    } else if (key == "spec") {
      const std::optional<std::string> file = y.String(v, "spec");
      if (!file) continue;
      sc.spec = Resolve(path, *file);
      sc.spec_where = y.Where(v.Mark());
      have_spec = true;
      if (const std::string problem = FileProblem(sc.spec); !problem.empty())
        y.Error(v.Mark(), "spec file '" + sc.spec + "': " + FileProblemSentence(problem));
    } else if (key == "scene") {
      const std::optional<std::string> file = y.String(v, "scene");
      if (!file) continue;
      sc.scene_path = Resolve(path, *file);
      sc.scene_where = y.Where(v.Mark());
      if (const std::string problem = FileProblem(sc.scene_path); !problem.empty()) {
        y.Error(v.Mark(), "scene file '" + sc.scene_path + "': " + FileProblemSentence(problem));
        continue;
      }
      Result<sim::Scene> scene = LoadSceneFile(sc.scene_path, overrides);
      for (const Diagnostic& d : scene.diagnostics()) scene_problems.push_back(d);
      if (scene.ok()) {
        sc.scene = std::move(scene).value();
        have_scene = true;
      } else {
        y.Error(v.Mark(), "the scene file '" + sc.scene_path + "' has errors (below)");
      }
    } else if (key == "plant") {
      sc.plant = y.String(v, "plant").value_or("");
      sc.plant_where = y.Where(v.Mark());
      if (sc.plant != "kinematic" && sc.plant != "mujoco")
        y.Error(v.Mark(), "unknown plant '" + sc.plant + "' (expected kinematic or mujoco)");
    } else if (key == "duration") {
      if (const auto d = y.Number(v, "duration", 0.0, Scenario::kMaxDuration)) {
        if (*d <= 0) {
          y.Error(v.Mark(), "'duration' must be positive (got " + v.Scalar() + ")");
        } else {
          sc.duration = *d;
        }
      }
    } else if (key == "limits") {
      ReadLimits(y, v, sc.limits);
    } else if (key == "bridge") {
      ReadBridge(y, v, sc.bridge);
    } else if (key == "press") {
      sc.press = y.Number(v, "press", 0.0, 0.2).value_or(sc.press);
    } else if (key == "start") {
      if (v.IsScalar() && v.Scalar() == "ready") {
        sc.start = control::PandaReadyPose();
      } else if (const auto q = y.Numbers(v, "start", 7, -4.0, 4.0)) {
        for (int i = 0; i < 7; ++i) {
          if ((*q)[i] < limits.q_min[i] || (*q)[i] > limits.q_max[i]) {
            y.Error(v[static_cast<std::size_t>(i)].Mark(),
                    "joint " + std::to_string(i + 1) +
                        " of 'start' is outside the Panda's limits [" +
                        std::to_string(limits.q_min[i]) + ", " + std::to_string(limits.q_max[i]) +
                        "] rad");
          }
          sc.start[i] = (*q)[i];
        }
      }
    } else if (key == "motions") {
      if (!v.IsMap()) {
        y.Error(v.Mark(), "'motions' maps the spec's motion names to model files");
        continue;
      }
      for (const auto& m : v) {
        MotionBinding b;
        const std::string name = y.Key(m.first);
        b.where = y.Where(m.first.Mark());
        if (m.second.IsScalar()) {
          b.model = Resolve(path, m.second.Scalar());
        } else if (m.second.IsMap() && m.second["model"]) {
          y.CheckKeys(m.second, {"model", "at"}, "motion '" + name + "'");
          b.model = Resolve(path, y.String(m.second["model"], "model").value_or(""));
          if (m.second["at"]) b.anchor = y.String(m.second["at"], "at").value_or("");
        } else {
          y.Error(m.second.Mark(), "a motion is a model file, or {model: FILE, at: TARGET}");
          continue;
        }
        std::string problem;
        const std::string json = ds::ModelSidecarPath(b.model, problem);
        if (!problem.empty()) {
          y.Error(m.second.Mark(), problem);
        } else if (problem = FileProblem(json); !problem.empty()) {
          y.Error(m.second.Mark(), "model file '" + json + "': " + FileProblemSentence(problem));
        }
        sc.motions[name] = b;
      }
    } else if (key == "events") {
      events = v;
      have_events = !v.IsNull();
    } else if (key == "random") {
      if (!v.IsMap()) {
        y.Error(v.Mark(), "'random' is {seed: N, stain: N, push: N, choose: N, drop: N, ...}");
        continue;
      }
      y.CheckKeys(v, {"seed", "stain", "push", "choose", "drop", "set", "enter", "dry", "move"},
                  "'random'");
      for (const auto& r : v) {
        const std::string k = y.Key(r.first);
        if (k == "seed") {
          if (const auto seed =
                  y.Integer(r.second, "seed", 0, std::numeric_limits<std::int64_t>::max()))
            sc.random.seed = static_cast<std::uint64_t>(*seed);
          continue;
        }
        int* count = k == "stain"    ? &sc.random.stain
                     : k == "push"   ? &sc.random.push
                     : k == "choose" ? &sc.random.choose
                     : k == "drop"   ? &sc.random.drop
                     : k == "set"    ? &sc.random.set
                     : k == "enter"  ? &sc.random.enter
                     : k == "dry"    ? &sc.random.dry
                     : k == "move"   ? &sc.random.move
                                     : nullptr;
        if (count == nullptr) continue;  // reported by CheckKeys
        if (const auto n = y.Integer(r.second, k, 0, RandomEvents::kMaxCount))
          *count = static_cast<int>(*n);
      }
    }
  }
  if (!have_spec) y.Error(root.Mark(), "a scenario needs 'spec: FILE'");
  if (!root["scene"])
    y.Error(root.Mark(), "a scenario needs 'scene: FILE' (the world around the robot)");
  // Random kinds the scene does not describe.
  if (have_scene) {
    const sim::RandomKinds& k = sc.scene.random;
    const YAML::Node r = root["random"];
    auto missing = [&](const char* kind, int count, bool described) {
      if (count > 0 && !described)
        y.Error(r[kind].Mark(), std::string("random '") + kind +
                                    "' events: the scene's 'random:' section does not say how (" +
                                    sc.scene_path + ")");
    };
    if (r && r.IsMap()) {
      missing("stain", sc.random.stain, !k.stain_on.empty());
      missing("choose", sc.random.choose, !k.choose.empty());
      missing("drop", sc.random.drop, !k.drop.empty());
      missing("set", sc.random.set, !k.sets.empty());
      missing("move", sc.random.move, !k.moves.empty());
      missing("enter", sc.random.enter, !k.enter.empty());
      missing("dry", sc.random.dry, !k.expire.empty());
    }
  }
  // Events, checked against the scene's world.
  if (have_events && !events.IsSequence()) {
    y.Error(events.Mark(), "'events' is a list of {t: SECONDS, ...}");
  } else if (have_events && events.size() > Scenario::kMaxEvents) {
    y.Error(events.Mark(), "more than " + std::to_string(Scenario::kMaxEvents) + " events");
  } else if (have_events && have_scene) {
    const std::unique_ptr<sim::World> world = sim::MakeSceneWorld(sc.scene);
    for (const auto& ev : events) {
      if (!ev.IsMap() || !ev["t"]) {
        y.Error(ev.Mark(), "an event needs 't' (seconds) and what happens");
        continue;
      }
      const std::optional<double> t = y.Number(ev["t"], "t", 0.0, Scenario::kMaxDuration);
      YamlEventFields fields(y, ev);
      sim::WorldEvent e;
      if (!DecodeEvent(fields, *world, e, {"t"}) || !t) continue;
      e.t = *t;
      if (e.t > sc.duration)
        y.Error(ev["t"].Mark(), "the event comes after the end of the episode");
      sc.scripted.push_back(std::move(e));
    }
  }
  std::vector<Diagnostic> diags = y.TakeDiagnostics();
  for (Diagnostic& d : scene_problems) diags.push_back(std::move(d));
  if (HasErrors(diags)) return Result<Scenario>::Failure(std::move(diags));
  DrawEvents(sc);
  return Result<Scenario>(std::move(sc), std::move(diags));
}

}  // namespace

Result<Scenario> LoadScenarioFile(const std::string& path,
                                  const std::vector<yaml::YamlOverride>& overrides) {
  std::string text;
  std::vector<Diagnostic> diags;
  if (!yaml::ReadTextFile(path, text, diags)) return Result<Scenario>::Failure(std::move(diags));
  return LoadScenario(text, path, overrides);
}

Result<Scenario> LoadScenarioSetting(const std::string& path, const std::vector<std::string>& set) {
  std::vector<yaml::YamlOverride> overrides;
  std::vector<Diagnostic> bad;
  for (const std::string& text : set) {
    if (auto parsed = yaml::ParseOverride(text, bad)) overrides.push_back(std::move(*parsed));
  }
  if (!bad.empty()) return Result<Scenario>::Failure(std::move(bad));
  return LoadScenarioFile(path, overrides);
}

}  // namespace rtlplan::runtime
