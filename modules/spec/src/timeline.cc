#include <yaml-cpp/yaml.h>

#include <algorithm>

#include "rtlplan/spec/spec.h"

namespace rtlplan::spec {

Result<Timeline> LoadTimeline(std::string_view yaml, const Spec& spec, std::string_view source) {
  std::vector<Diagnostic> diags;
  auto error = [&](const YAML::Mark& m, std::string message) {
    Diagnostic d;
    d.source = std::string(source);
    if (m.line >= 0) d.location = {m.line + 1, m.column + 1};
    d.message = std::move(message);
    diags.push_back(std::move(d));
  };
  Timeline tl;
  tl.reach_time.assign(spec.behaviours.size(), 1.0);
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml));
  } catch (const YAML::Exception& e) {
    error(e.mark, "YAML syntax: " + e.msg);
    return Result<Timeline>::Failure(std::move(diags));
  }
  if (!root.IsMap()) {
    error(root.Mark(), "a timeline is a mapping with rate, duration, reach_time and events");
    return Result<Timeline>::Failure(std::move(diags));
  }
  auto number = [&](const YAML::Node& n, const char* what, double& out) {
    try {
      if (!n.IsScalar()) throw YAML::Exception(n.Mark(), "");
      out = n.as<double>();
      if (!(out >= 0)) error(n.Mark(), std::string("'") + what + "' must not be negative");
    } catch (const YAML::Exception&) {
      error(n.Mark(), std::string("'") + what + "' must be a number");
    }
  };
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>("");
    if (key == "rate") {
      number(kv.second, "rate", tl.rate);
      if (tl.rate <= 0) error(kv.second.Mark(), "'rate' must be positive");
    } else if (key == "duration") {
      number(kv.second, "duration", tl.duration);
    } else if (key == "reach_time") {
      if (!kv.second.IsMap()) {
        error(kv.second.Mark(), "'reach_time' maps reach behaviours to seconds");
        continue;
      }
      for (const auto& r : kv.second) {
        const std::string name = r.first.as<std::string>("");
        const int b = spec.BehaviourIndex(name);
        if (b < 0) {
          error(r.first.Mark(), "'" + name + "' is not a behaviour of the spec");
          continue;
        }
        number(r.second, "reach_time", tl.reach_time[b]);
      }
    } else if (key == "events") {
      if (!kv.second.IsSequence()) {
        error(kv.second.Mark(), "'events' is a list of {t: SECONDS, observation: true|false}");
        continue;
      }
      for (const auto& ev : kv.second) {
        if (!ev.IsMap() || !ev["t"]) {
          error(ev.Mark(), "an event needs 't' (seconds) and observations to set");
          continue;
        }
        Timeline::Event e;
        for (const auto& f : ev) {
          const std::string name = f.first.as<std::string>("");
          if (name == "t") {
            number(f.second, "t", e.t);
            continue;
          }
          const int o = spec.ObservationIndex(name);
          if (o < 0) {
            error(f.first.Mark(), "'" + name + "' is not an observation of the spec");
            continue;
          }
          try {
            e.set.emplace_back(o, f.second.as<bool>());
          } catch (const YAML::Exception&) {
            error(f.second.Mark(), "'" + name + "' must be true or false");
          }
        }
        tl.events.push_back(std::move(e));
      }
    } else {
      error(kv.first.Mark(),
            "unknown key '" + key + "' (expected rate, duration, reach_time, events)");
    }
  }
  std::stable_sort(tl.events.begin(), tl.events.end(),
                   [](const Timeline::Event& a, const Timeline::Event& b) { return a.t < b.t; });
  if (tl.duration <= 0) tl.duration = (tl.events.empty() ? 0.0 : tl.events.back().t) + 1.0;
  if (HasErrors(diags)) return Result<Timeline>::Failure(std::move(diags));
  return Result<Timeline>(std::move(tl), std::move(diags));
}

}  // namespace rtlplan::spec
