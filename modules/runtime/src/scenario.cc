#include "rtlplan/runtime/scenario.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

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
  std::vector<Diagnostic> diags;
  auto error = [&](const YAML::Mark& m, std::string message) {
    Diagnostic d;
    d.source = path;
    if (m.line >= 0) d.location = {m.line + 1, m.column + 1};
    d.message = std::move(message);
    diags.push_back(std::move(d));
  };
  Scenario sc;
  sc.source = path;
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml));
  } catch (const YAML::Exception& e) {
    error(e.mark, "YAML syntax: " + e.msg);
    return Result<Scenario>::Failure(std::move(diags));
  }
  if (!root.IsMap()) {
    error(root.Mark(),
          "a scenario is a mapping (spec, world, plant, duration, motions, events, ...)");
    return Result<Scenario>::Failure(std::move(diags));
  }
  auto number = [&](const YAML::Node& n, const std::string& what, double& out, bool positive) {
    try {
      if (!n.IsScalar()) throw YAML::Exception(n.Mark(), "");
      out = n.as<double>();
      if (!std::isfinite(out) || (positive ? !(out > 0) : !(out >= 0)))
        error(n.Mark(), "'" + what + "' must be " + (positive ? "positive" : "non-negative"));
    } catch (const YAML::Exception&) {
      error(n.Mark(), "'" + what + "' must be a number");
    }
  };
  auto integer = [&](const YAML::Node& n, const std::string& what, int& out) {
    try {
      out = n.as<int>();
      if (out < 0) error(n.Mark(), "'" + what + "' must not be negative");
    } catch (const YAML::Exception&) {
      error(n.Mark(), "'" + what + "' must be a whole number");
    }
  };
  auto vec = [&](const YAML::Node& n, const std::string& what, int size, Eigen::VectorXd& out) {
    if (!n.IsSequence() || static_cast<int>(n.size()) != size) {
      error(n.Mark(), "'" + what + "' must be a list of " + std::to_string(size) + " numbers");
      return false;
    }
    out.resize(size);
    for (int i = 0; i < size; ++i) {
      try {
        out[i] = n[static_cast<std::size_t>(i)].as<double>();
      } catch (const YAML::Exception&) {
        error(n[static_cast<std::size_t>(i)].Mark(), "'" + what + "' must hold numbers");
        return false;
      }
    }
    return true;
  };
  YAML::Mark world_mark, events_mark;
  YAML::Node events;
  bool have_spec = false;
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>("");
    const YAML::Node& v = kv.second;
    if (key == "name") {
      sc.name = v.as<std::string>("");
    } else if (key == "spec") {
      sc.spec = Resolve(path, v.as<std::string>(""));
      have_spec = true;
      if (!fs::exists(sc.spec)) error(v.Mark(), "spec file '" + sc.spec + "' does not exist");
    } else if (key == "world") {
      sc.world = v.as<std::string>("");
      world_mark = v.Mark();
      if (!sim::MakeWorld(sc.world))
        error(v.Mark(), "unknown world '" + sc.world + "' (expected whiteboard or mannequin)");
    } else if (key == "plant") {
      sc.plant = v.as<std::string>("");
      if (sc.plant != "kinematic" && sc.plant != "mujoco")
        error(v.Mark(), "unknown plant '" + sc.plant + "' (expected kinematic or mujoco)");
    } else if (key == "duration") {
      number(v, "duration", sc.duration, true);
    } else if (key == "press") {
      number(v, "press", sc.press, false);
    } else if (key == "start") {
      if (v.IsScalar() && v.as<std::string>("") == "ready") {
        sc.start = control::PandaReadyPose();
      } else {
        Eigen::VectorXd q;
        if (vec(v, "start", 7, q)) sc.start = q;
      }
    } else if (key == "reach") {
      if (!v.IsMap()) {
        error(v.Mark(), "'reach' is {epsilon: M, speed: M/S}");
        continue;
      }
      for (const auto& r : v) {
        const std::string k = r.first.as<std::string>("");
        if (k == "epsilon") {
          number(r.second, "epsilon", sc.reach_epsilon, true);
        } else if (k == "speed") {
          number(r.second, "speed", sc.reach_speed, true);
        } else {
          error(r.first.Mark(), "unknown key '" + k + "' (expected epsilon, speed)");
        }
      }
    } else if (key == "motions") {
      if (!v.IsMap()) {
        error(v.Mark(), "'motions' maps the spec's motion names to model files");
        continue;
      }
      for (const auto& m : v) {
        MotionBinding b;
        const std::string name = m.first.as<std::string>("");
        if (m.second.IsScalar()) {
          b.model = Resolve(path, m.second.as<std::string>(""));
        } else if (m.second.IsMap() && m.second["model"]) {
          b.model = Resolve(path, m.second["model"].as<std::string>(""));
          if (m.second["at"]) b.anchor = m.second["at"].as<std::string>("");
          for (const auto& f : m.second) {
            const std::string k = f.first.as<std::string>("");
            if (k != "model" && k != "at")
              error(f.first.Mark(), "unknown key '" + k + "' (expected model, at)");
          }
        } else {
          error(m.second.Mark(), "a motion is a model file, or {model: FILE, at: TARGET}");
          continue;
        }
        if (!fs::exists(b.model))
          error(m.second.Mark(), "model file '" + b.model + "' does not exist");
        sc.motions[name] = b;
      }
    } else if (key == "events") {
      events = v;
      events_mark = v.Mark();
    } else if (key == "random") {
      if (!v.IsMap()) {
        error(v.Mark(), "'random' is {seed: N, stains: N, drops: N, pushes: N, choices: N, ...}");
        continue;
      }
      for (const auto& r : v) {
        const std::string k = r.first.as<std::string>("");
        if (k == "seed") {
          try {
            sc.random.seed = r.second.as<std::uint64_t>();
          } catch (const YAML::Exception&) {
            error(r.second.Mark(), "'seed' must be a whole number");
          }
        } else if (k == "stains") {
          integer(r.second, k, sc.random.stains);
        } else if (k == "drops") {
          integer(r.second, k, sc.random.drops);
        } else if (k == "pushes") {
          integer(r.second, k, sc.random.pushes);
        } else if (k == "choices") {
          integer(r.second, k, sc.random.choices);
        } else if (k == "gestures") {
          integer(r.second, k, sc.random.gestures);
        } else if (k == "persons") {
          integer(r.second, k, sc.random.persons);
        } else if (k == "dries") {
          integer(r.second, k, sc.random.dries);
        } else {
          error(r.first.Mark(),
                "unknown key '" + k +
                    "' (expected seed, stains, drops, pushes, choices, gestures, persons, dries)");
        }
      }
    } else {
      error(kv.first.Mark(), "unknown key '" + key +
                                 "' (expected name, spec, world, plant, duration, start, motions, "
                                 "press, reach, events, random)");
    }
  }
  if (!have_spec) error(root.Mark(), "a scenario needs 'spec: FILE'");
  // Events, checked against the world.
  const auto world = sim::MakeWorld(sc.world);
  if (events && !events.IsSequence()) {
    error(events_mark, "'events' is a list of {t: SECONDS, ...}");
  } else if (events) {
    for (const auto& ev : events) {
      if (!ev.IsMap() || !ev["t"]) {
        error(ev.Mark(), "an event needs 't' (seconds) and what happens");
        continue;
      }
      sim::WorldEvent e;
      bool what = false;
      for (const auto& f : ev) {
        const std::string k = f.first.as<std::string>("");
        const YAML::Node& val = f.second;
        if (k == "t") {
          number(val, "t", e.t, false);
        } else if (k == "choose" || k == "gesture" || k == "person") {
          e.kind = k == "choose"    ? sim::WorldEvent::Kind::kChoose
                   : k == "gesture" ? sim::WorldEvent::Kind::kGesture
                                    : sim::WorldEvent::Kind::kPerson;
          e.value = val.as<std::string>("");
          what = true;
        } else if (k == "stain") {
          e.kind = sim::WorldEvent::Kind::kStain;
          Eigen::VectorXd p;
          if (vec(val, "stain", 2, p)) e.position = Vec3(p[0], p[1], 0.0);
          what = true;
        } else if (k == "radius") {
          number(val, "radius", e.radius, true);
        } else if (k == "drop_eraser") {
          e.kind = sim::WorldEvent::Kind::kDropEraser;
          what = true;
        } else if (k == "dry_towel") {
          e.kind = sim::WorldEvent::Kind::kDryTowel;
          what = true;
        } else if (k == "push") {
          e.kind = sim::WorldEvent::Kind::kPush;
          Eigen::VectorXd f3;
          if (vec(val, "push", 3, f3)) e.force = f3;
          what = true;
        } else if (k == "duration") {
          number(val, "duration", e.duration, true);
        } else {
          error(f.first.Mark(),
                "unknown event key '" + k +
                    "' (expected t, choose, stain, radius, drop_eraser, push, duration, "
                    "gesture, person, dry_towel)");
        }
      }
      if (!what) {
        error(ev.Mark(), "the event says nothing happens (choose, stain, drop_eraser, push, ...)");
        continue;
      }
      std::string why;
      if (world && !world->Accepts(e, why)) {
        error(ev.Mark(), why);
        continue;
      }
      if (e.t > sc.duration) error(ev.Mark(), "the event comes after the end of the episode");
      sc.scripted.push_back(std::move(e));
    }
  }
  DrawEvents(sc);
  if (HasErrors(diags)) return Result<Scenario>::Failure(std::move(diags));
  return Result<Scenario>(std::move(sc), std::move(diags));
}

Result<Scenario> LoadScenarioFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    Diagnostic d;
    d.source = path;
    d.message = "cannot open the scenario file";
    return Result<Scenario>::Failure({d});
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  return LoadScenario(ss.str(), path);
}

}  // namespace rtlplan::runtime
