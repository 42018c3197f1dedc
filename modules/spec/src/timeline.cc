#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>
#include <vector>

#include "rtlplan/spec/spec.h"
#include "rtlplan/yaml/yaml.h"

namespace rtlplan::spec {

Result<Timeline> LoadTimeline(std::string_view yaml, const Spec& spec, std::string_view source) {
  yaml::YamlReader y(yaml, source);
  Timeline tl;
  tl.reach_time.assign(spec.behaviours.size(), 1.0);
  const std::optional<YAML::Node> loaded = y.Load();
  if (!loaded) return Result<Timeline>::Failure(y.TakeDiagnostics());
  const YAML::Node& root = *loaded;
  if (!root.IsMap()) {
    y.Error(root.Mark(), "a timeline is a mapping with rate, duration, reach_time and events");
    return Result<Timeline>::Failure(y.TakeDiagnostics());
  }
  y.CheckKeys(root, {"rate", "duration", "reach_time", "events"}, "the timeline");
  YAML::Mark duration_mark = root.Mark(), rate_mark = root.Mark();
  double last_t = 0;                                   // the latest event time so far
  std::vector<std::pair<double, YAML::Mark>> t_marks;  // each event's time and place
  for (const auto& kv : root) {
    const std::string key = y.Key(kv.first);
    if (key == "rate") {
      rate_mark = kv.second.Mark();
      tl.rate = y.Number(kv.second, "rate", 1e-3, Timeline::kMaxRate).value_or(tl.rate);
    } else if (key == "duration") {
      duration_mark = kv.second.Mark();
      tl.duration =
          y.Number(kv.second, "duration", 1e-3, Timeline::kMaxDuration).value_or(tl.duration);
    } else if (key == "reach_time") {
      if (!kv.second.IsMap()) {
        y.Error(kv.second.Mark(), "'reach_time' maps reach behaviours to seconds");
        continue;
      }
      for (const auto& r : kv.second) {
        const std::string name = y.Key(r.first);
        const int b = spec.BehaviourIndex(name);
        if (b < 0) {
          y.Error(r.first.Mark(), "'" + name + "' is not a behaviour of the spec");
          continue;
        }
        if (!spec.behaviours[b].durative()) {
          y.Warning(r.first.Mark(), "'" + name +
                                        "' is a motion: it runs until the planner switches, "
                                        "its reach time is not used");
        }
        tl.reach_time[b] =
            y.Number(r.second, "reach_time", 0.0, Timeline::kMaxDuration).value_or(1.0);
      }
    } else if (key == "events") {
      if (!kv.second.IsSequence()) {
        y.Error(kv.second.Mark(), "'events' is a list of {t: SECONDS, observation: true|false}");
        continue;
      }
      for (const auto& ev : kv.second) {
        if (!ev.IsMap() || !ev["t"]) {
          y.Error(ev.Mark(), "an event needs 't' (seconds) and observations to set");
          continue;
        }
        Timeline::Event e;
        for (const auto& f : ev) {
          const std::string name = y.Key(f.first);
          if (name == "t") {
            const std::optional<double> t = y.Number(f.second, "t", 0.0, Timeline::kMaxDuration);
            e.t = t.value_or(0.0);
            // Events come in time order: one listed after a later one is a mistake (sorted,
            // it would happen before what the file says precedes it).
            if (t && !tl.events.empty() && *t < last_t) {
              std::ostringstream m;
              m << "'t' goes back: " << *t << " s after the event at " << last_t
                << " s (list the events in time order)";
              y.Error(f.second.Mark(), m.str());
            }
            if (t) {
              last_t = std::max(last_t, *t);
              t_marks.push_back({*t, f.second.Mark()});
            }
            continue;
          }
          const int o = spec.ObservationIndex(name);
          if (o < 0) {
            y.Error(f.first.Mark(), "'" + name + "' is not an observation of the spec");
            continue;
          }
          if (const std::optional<bool> v = y.Bool(f.second, name)) e.set.emplace_back(o, *v);
        }
        tl.events.push_back(std::move(e));
      }
    }
  }
  if (tl.duration <= 0) {
    tl.duration = (tl.events.empty() ? 0.0 : last_t) + 1.0;
  } else {
    // An event after the end would never happen: say so where it is.
    for (const auto& [t, mark] : t_marks) {
      if (t > tl.duration) {
        std::ostringstream m;
        m << "the event at t = " << t << " s comes after the end of the replay (duration "
          << tl.duration << " s)";
        y.Error(mark, m.str());
      }
    }
  }
  // The replay ticks rate × duration times: bounded.
  const double ticks = std::floor(tl.rate * tl.duration);
  if (!y.has_errors() && ticks > static_cast<double>(Timeline::kMaxTicks)) {
    y.Error(root["duration"] ? duration_mark : rate_mark,
            "the replay would take " + std::to_string(static_cast<long long>(ticks)) +
                " ticks (rate × duration); at most " + std::to_string(Timeline::kMaxTicks));
  }
  if (y.has_errors()) return Result<Timeline>::Failure(y.TakeDiagnostics());
  return Result<Timeline>(std::move(tl), y.TakeDiagnostics());
}

}  // namespace rtlplan::spec
