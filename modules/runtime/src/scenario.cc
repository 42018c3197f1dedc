#include "rtlplan/runtime/scenario.h"

#include <yaml-cpp/yaml.h>

#include <limits>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "rtlplan/spec/yaml.h"

namespace rtlplan::runtime {

namespace {

namespace fs = std::filesystem;

std::string Resolve(const std::string& scenario_path, const std::string& relative) {
  const fs::path p(relative);
  if (p.is_absolute()) return relative;
  return (fs::path(scenario_path).parent_path() / p).lexically_normal().string();
}

}  // namespace

std::vector<sim::WorldEvent> DrawRandomEvents(const RandomEvents& r, std::string_view world,
                                              double duration) {
  std::mt19937_64 rng(r.seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<sim::WorldEvent> out;
  // Times leave the first 5 % and the last 25 % of the episode alone, so that what
  // happens can be dealt with before the end (the verdicts judge the whole run).
  auto time = [&] { return duration * (0.05 + 0.7 * u(rng)); };
  auto add = [&](sim::WorldEvent e) { out.push_back(std::move(e)); };
  const bool board = world == "whiteboard";
  for (int i = 0; i < r.stains && board; ++i) {
    sim::WorldEvent e;
    e.kind = sim::WorldEvent::Kind::kStain;
    e.t = time();
    e.radius = 0.02 + 0.01 * u(rng);  // what the wiping motion of the example covers
    e.position = Vec3(0.32 + 0.26 * u(rng), -0.4 + 0.8 * u(rng), 0.0);
    add(e);
  }
  for (int i = 0; i < r.drops && board; ++i) {
    sim::WorldEvent e;
    e.kind = sim::WorldEvent::Kind::kDropEraser;
    e.t = time();
    add(e);
  }
  for (int i = 0; i < r.pushes; ++i) {
    sim::WorldEvent e;
    e.kind = sim::WorldEvent::Kind::kPush;
    e.t = time();
    const double angle = 2 * M_PI * u(rng);
    const double f = 5.0 + 15.0 * u(rng);  // below the eraser's drop threshold
    e.force = Vec3(f * std::cos(angle), f * std::sin(angle), 5.0 * u(rng));
    e.duration = 0.2 + 0.3 * u(rng);
    add(e);
  }
  for (int i = 0; i < r.choices; ++i) {
    sim::WorldEvent e;
    e.kind = sim::WorldEvent::Kind::kChoose;
    e.t = time();
    e.value = board ? (u(rng) < 0.5 ? "left" : "right") : (u(rng) < 0.5 ? "legs" : "hands");
    add(e);
  }
  for (int i = 0; i < r.gestures && !board; ++i) {
    sim::WorldEvent on, off;
    on.kind = off.kind = sim::WorldEvent::Kind::kGesture;
    on.t = time();
    on.value = "back";
    off.t = std::min(duration, on.t + 5.0 + 10.0 * u(rng));
    off.value = "none";
    add(on);
    add(off);
  }
  for (int i = 0; i < r.persons && !board; ++i) {
    sim::WorldEvent e;
    e.kind = sim::WorldEvent::Kind::kPerson;
    e.t = time();
    e.value = "enter";
    add(e);
  }
  for (int i = 0; i < r.dries && !board; ++i) {
    sim::WorldEvent e;
    e.kind = sim::WorldEvent::Kind::kDryTowel;
    e.t = time();
    add(e);
  }
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.t < b.t; });
  return out;
}

void DrawEvents(Scenario& sc) {
  sc.events = sc.scripted;
  for (auto& e : DrawRandomEvents(sc.random, sc.world, sc.duration))
    sc.events.push_back(std::move(e));
  std::stable_sort(sc.events.begin(), sc.events.end(),
                   [](const auto& a, const auto& b) { return a.t < b.t; });
}

Result<Scenario> LoadScenario(std::string_view yaml, const std::string& path) {
  spec::YamlReader y(yaml, path);
  Scenario sc;
  sc.source = path;
  const std::optional<YAML::Node> loaded = y.Load();
  if (!loaded) return Result<Scenario>::Failure(y.TakeDiagnostics());
  const YAML::Node& root = *loaded;
  if (!root.IsMap()) {
    y.Error(root.Mark(),
            "a scenario is a mapping (spec, world, plant, duration, motions, events, ...)");
    return Result<Scenario>::Failure(y.TakeDiagnostics());
  }
  y.CheckKeys(root,
              {"name", "spec", "world", "plant", "duration", "start", "motions", "press", "reach",
               "events", "random"},
              "the scenario");
  YAML::Node events;
  bool have_events = false;
  bool have_spec = false;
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
      std::error_code ec;
      if (!fs::is_regular_file(sc.spec, ec))
        y.Error(v.Mark(), "spec file '" + sc.spec + "' does not exist (or is not a file)");
    } else if (key == "world") {
      sc.world = y.String(v, "world").value_or("");
      sc.world_where = y.Where(v.Mark());
      if (!sim::MakeWorld(sc.world))
        y.Error(v.Mark(), "unknown world '" + sc.world + "' (expected whiteboard or mannequin)");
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
    } else if (key == "press") {
      sc.press = y.Number(v, "press", 0.0, 0.2).value_or(sc.press);
    } else if (key == "start") {
      if (v.IsScalar() && v.Scalar() == "ready") {
        sc.start = control::PandaReadyPose();
      } else if (const auto q = y.Numbers(v, "start", 7, -4.0, 4.0)) {
        for (int i = 0; i < 7; ++i) {
          if ((*q)[i] < limits.q_min[i] || (*q)[i] > limits.q_max[i]) {
            y.Error(v[static_cast<std::size_t>(i)].Mark(),
                    "joint " + std::to_string(i + 1) + " of 'start' is outside the Panda's limits [" +
                        std::to_string(limits.q_min[i]) + ", " + std::to_string(limits.q_max[i]) +
                        "] rad");
          }
          sc.start[i] = (*q)[i];
        }
      }
    } else if (key == "reach") {
      if (!v.IsMap()) {
        y.Error(v.Mark(), "'reach' is {epsilon: M, speed: M/S}");
        continue;
      }
      y.CheckKeys(v, {"epsilon", "speed"}, "'reach'");
      if (v["epsilon"]) sc.reach_epsilon = y.Number(v["epsilon"], "epsilon", 1e-4, 1.0).value_or(sc.reach_epsilon);
      if (v["speed"]) sc.reach_speed = y.Number(v["speed"], "speed", 1e-3, 2.0).value_or(sc.reach_speed);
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
        fs::path json(b.model);
        if (json.extension() != ".json") json.replace_extension(".json");
        std::error_code ec;
        if (!fs::is_regular_file(json, ec))
          y.Error(m.second.Mark(), "model file '" + json.string() + "' does not exist");
        sc.motions[name] = b;
      }
    } else if (key == "events") {
      events = v;
      have_events = !v.IsNull();
    } else if (key == "random") {
      if (!v.IsMap()) {
        y.Error(v.Mark(), "'random' is {seed: N, stains: N, drops: N, pushes: N, choices: N, ...}");
        continue;
      }
      y.CheckKeys(v, {"seed", "stains", "drops", "pushes", "choices", "gestures", "persons", "dries"},
                  "'random'");
      for (const auto& r : v) {
        const std::string k = y.Key(r.first);
        if (k == "seed") {
          if (const auto seed = y.Integer(r.second, "seed", 0, std::numeric_limits<std::int64_t>::max()))
            sc.random.seed = static_cast<std::uint64_t>(*seed);
          continue;
        }
        int* count = k == "stains"     ? &sc.random.stains
                     : k == "drops"    ? &sc.random.drops
                     : k == "pushes"   ? &sc.random.pushes
                     : k == "choices"  ? &sc.random.choices
                     : k == "gestures" ? &sc.random.gestures
                     : k == "persons"  ? &sc.random.persons
                     : k == "dries"    ? &sc.random.dries
                                       : nullptr;
        if (count == nullptr) continue;  // reported by CheckKeys
        if (const auto n = y.Integer(r.second, k, 0, RandomEvents::kMaxCount)) *count = static_cast<int>(*n);
      }
    }
  }
  if (!have_spec) y.Error(root.Mark(), "a scenario needs 'spec: FILE'");
  // Events, checked against the world.
  const auto world = sim::MakeWorld(sc.world);
  if (have_events && !events.IsSequence()) {
    y.Error(events.Mark(), "'events' is a list of {t: SECONDS, ...}");
  } else if (have_events && events.size() > Scenario::kMaxEvents) {
    y.Error(events.Mark(), "more than " + std::to_string(Scenario::kMaxEvents) + " events");
  } else if (have_events) {
    for (const auto& ev : events) {
      if (!ev.IsMap() || !ev["t"]) {
        y.Error(ev.Mark(), "an event needs 't' (seconds) and what happens");
        continue;
      }
      sim::WorldEvent e;
      std::string what;  // the key that says what happens
      bool bad = false;
      for (const auto& f : ev) {
        const std::string k = y.Key(f.first);
        const YAML::Node& val = f.second;
        const bool kind = k == "choose" || k == "gesture" || k == "person" || k == "stain" ||
                          k == "drop_eraser" || k == "dry_towel" || k == "push";
        if (kind && !what.empty()) {
          y.Error(f.first.Mark(), "an event does one thing: it has '" + what + "' already, and '" +
                                      k + "' (write two events)");
          bad = true;
          continue;
        }
        if (kind) what = k;
        if (k == "t") {
          e.t = y.Number(val, "t", 0.0, Scenario::kMaxDuration).value_or(0.0);
        } else if (k == "choose" || k == "gesture" || k == "person") {
          e.kind = k == "choose"    ? sim::WorldEvent::Kind::kChoose
                   : k == "gesture" ? sim::WorldEvent::Kind::kGesture
                                    : sim::WorldEvent::Kind::kPerson;
          e.value = y.String(val, k).value_or("");
        } else if (k == "stain") {
          e.kind = sim::WorldEvent::Kind::kStain;
          if (const auto p = y.Numbers(val, "stain", 2, -10.0, 10.0)) e.position = Vec3((*p)[0], (*p)[1], 0.0);
        } else if (k == "radius") {
          e.radius = y.Number(val, "radius", 1e-3, 0.2).value_or(e.radius);
        } else if (k == "drop_eraser" || k == "dry_towel") {
          e.kind = k == "drop_eraser" ? sim::WorldEvent::Kind::kDropEraser
                                      : sim::WorldEvent::Kind::kDryTowel;
          const std::optional<bool> on = y.Bool(val, k);
          if (on && !*on) {
            y.Error(val.Mark(), "'" + k + ": false' says nothing happens; leave the event out");
            bad = true;
          }
        } else if (k == "push") {
          e.kind = sim::WorldEvent::Kind::kPush;
          if (const auto f3 = y.Numbers(val, "push", 3, -200.0, 200.0)) e.force = Vec3((*f3)[0], (*f3)[1], (*f3)[2]);
        } else if (k == "duration") {
          e.duration = y.Number(val, "duration", 1e-3, 10.0).value_or(e.duration);
        } else {
          y.Error(f.first.Mark(),
                  "unknown event key '" + k +
                      "' (expected t, choose, stain, radius, drop_eraser, push, duration, "
                      "gesture, person, dry_towel)");
          bad = true;
        }
      }
      if (bad) continue;
      if (what.empty()) {
        y.Error(ev.Mark(), "the event says nothing happens (choose, stain, drop_eraser, push, ...)");
        continue;
      }
      std::string why;
      if (world && !world->Accepts(e, why)) {
        y.Error(ev.Mark(), why);
        continue;
      }
      if (e.t > sc.duration) y.Error(ev.Mark(), "the event comes after the end of the episode");
      sc.scripted.push_back(std::move(e));
    }
  }
  if (y.has_errors()) return Result<Scenario>::Failure(y.TakeDiagnostics());
  DrawEvents(sc);
  return Result<Scenario>(std::move(sc), y.TakeDiagnostics());
}

Result<Scenario> LoadScenarioFile(const std::string& path) {
  std::string text;
  std::vector<Diagnostic> diags;
  if (!spec::ReadTextFile(path, text, diags)) return Result<Scenario>::Failure(std::move(diags));
  return LoadScenario(text, path);
}

}  // namespace rtlplan::runtime
