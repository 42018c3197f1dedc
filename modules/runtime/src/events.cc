#include "rtlplan/runtime/events.h"

#include "rtlplan/core/suggest.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

namespace rtlplan::runtime {
namespace {

// Every kind's name, in the world's order (sim::EventKindName).
const std::vector<const char*>& Kinds() {
  static const std::vector<const char*> names = [] {
    std::vector<const char*> out;
    for (int i = 0; i < sim::kEventKindCount; ++i)
      out.push_back(sim::EventKindName(static_cast<sim::WorldEvent::Kind>(i)));
    return out;
  }();
  return names;
}

std::string KindList() {
  std::string out;
  const std::vector<const char*>& k = Kinds();
  for (std::size_t i = 0; i < k.size(); ++i) out += std::string(i == 0 ? "" : ", ") + k[i];
  return out;
}

// The parameters each kind may carry besides its own key.
std::vector<std::string> ParametersOf(const std::string& kind) {
  if (kind == "choose") return {"choice"};
  if (kind == "set") return {"value"};
  if (kind == "stain") return {"on", "radius"};
  if (kind == "push") return {"duration"};
  if (kind == "move") return {"to", "duration"};
  return {};
}

std::string Number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

// The shortest text that reads back as the same double (JSON for the logs).
std::string Exact(double v) {
  char b[32];
  const auto r = std::to_chars(b, b + sizeof b, v);
  return std::string(b, r.ptr);
}

std::string Quoted(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) continue;
    out += c;
  }
  return out + "\"";
}

// An event's fields in a JSON object; the first mistake is kept.
class JsonEventFields final : public EventFields {
 public:
  explicit JsonEventFields(const nlohmann::json& j) : j_(j) {}
  std::vector<std::string> Keys() const override {
    std::vector<std::string> out;
    for (auto it = j_.begin(); it != j_.end(); ++it) out.push_back(it.key());
    return out;
  }
  bool Has(const std::string& key) const override { return j_.contains(key); }
  std::optional<std::string> String(const std::string& key) override {
    const nlohmann::json& v = j_.at(key);
    if (!v.is_string() || v.get_ref<const std::string&>().size() > 128) {
      Error(key, "'" + key + "' must be a name (a string of at most 128 bytes)");
      return std::nullopt;
    }
    return v.get<std::string>();
  }
  std::optional<double> Number(const std::string& key, double lo, double hi) override {
    const nlohmann::json& v = j_.at(key);
    if (!v.is_number()) {
      Error(key, "'" + key + "' must be a number");
      return std::nullopt;
    }
    if (!std::isfinite(v.get<double>()) || v.get<double>() < lo || v.get<double>() > hi) {
      std::ostringstream s;
      s << "'" << key << "' must lie in [" << lo << ", " << hi << "], got " << v.dump();
      Error(key, s.str());
      return std::nullopt;
    }
    return v.get<double>();
  }
  std::optional<std::vector<double>> Numbers(const std::string& key, std::size_t size, double lo,
                                             double hi) override {
    const nlohmann::json& a = j_.at(key);
    if (!a.is_array() || a.size() != size) {
      Error(key, "'" + key + "' must be a list of " + std::to_string(size) + " numbers");
      return std::nullopt;
    }
    std::vector<double> out;
    for (const nlohmann::json& v : a) {
      if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() < lo ||
          v.get<double>() > hi) {
        std::ostringstream m;
        m << "'" << key << "' must hold numbers in [" << lo << ", " << hi << "]";
        Error(key, m.str());
        return std::nullopt;
      }
      out.push_back(v.get<double>());
    }
    return out;
  }
  std::optional<bool> Bool(const std::string& key) override {
    const nlohmann::json& v = j_.at(key);
    if (!v.is_boolean()) {
      Error(key, "'" + key + "' must be true or false");
      return std::nullopt;
    }
    return v.get<bool>();
  }
  void Error(const std::string&, const std::string& message) override {
    if (message_.empty()) message_ = message;
  }
  const std::string& message() const noexcept { return message_; }

 private:
  const nlohmann::json& j_;
  std::string message_;
};

}  // namespace

bool DecodeEventJson(std::string_view text, const sim::World& world, sim::WorldEvent& out,
                     std::string& error) {
  if (text.size() > kMaxJsonBytes) {
    error = "an event is at most " + std::to_string(kMaxJsonBytes) + " bytes of JSON";
    return false;
  }
  // Depth is bounded by the size; the parser does not throw (allow_exceptions = false).
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    error = "an event is a JSON object such as {\"drop\": \"eraser\"} or {\"push\": [0, 20, 0]}";
    return false;
  }
  JsonEventFields fields(j);
  if (DecodeEvent(fields, world, out)) return true;
  error = fields.message();
  return false;
}

bool DecodeEvent(EventFields& f, const sim::World& world, sim::WorldEvent& e,
                 const std::vector<std::string>& extra) {
  const sim::Scene& scene = world.scene();
  // Exactly one kind.
  std::string kind;
  for (const char* k : Kinds()) {
    if (!f.Has(k)) continue;
    if (!kind.empty()) {
      f.Error(k, "an event does one thing: it has '" + kind + "' already, and '" + k +
                     "' (write two events)");
      return false;
    }
    kind = k;
  }
  if (kind.empty()) {
    // A key no event takes is the likelier mistake (a misspelt kind): name it.
    for (const std::string& k : f.Keys()) {
      if (std::find(extra.begin(), extra.end(), k) != extra.end()) continue;
      bool parameter = false;
      for (const char* other : Kinds()) {
        const std::vector<std::string> p = ParametersOf(other);
        parameter = parameter || std::find(p.begin(), p.end(), k) != p.end();
      }
      if (!parameter) {
        std::vector<std::string> words(Kinds().begin(), Kinds().end());
        for (const char* other : Kinds()) {
          for (const std::string& p : ParametersOf(other)) words.push_back(p);
        }
        f.Error(k, "unknown event key '" + k + "' (an event is one of " + KindList() + ")" +
                       DidYouMean(k, words));
        return false;
      }
    }
    f.Error("",
            "the event says nothing happens (choose, set, stain, drop, push, move, dry, enter or "
            "leave)");
    return false;
  }
  // No key it does not take.
  std::vector<std::string> allowed = ParametersOf(kind);
  allowed.push_back(kind);
  allowed.insert(allowed.end(), extra.begin(), extra.end());
  bool ok = true;
  for (const std::string& k : f.Keys()) {
    if (std::find(allowed.begin(), allowed.end(), k) != allowed.end()) continue;
    std::string list;
    for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
    f.Error(k, "'" + kind + "' takes no '" + k + "' (it takes " + list + ")");
    ok = false;
  }
  if (!ok) return false;
  e = sim::WorldEvent{};
  if (kind == "choose") {
    e.kind = sim::WorldEvent::Kind::kChoose;
    const std::optional<std::string> option = f.String("choose");
    if (!option) return false;
    e.value = *option;
    if (f.Has("choice")) {
      const std::optional<std::string> c = f.String("choice");
      if (!c) return false;
      e.name = *c;
    } else {
      const int c = scene.ChoiceWithOption(e.value);
      if (c < 0) {
        int having = 0;
        for (const sim::Choice& ch : scene.choices) {
          having += std::count(ch.options.begin(), ch.options.end(), e.value) > 0;
        }
        f.Error("choose", having == 0 ? "no choice of the scene has the option '" + e.value + "'"
                                      : "several choices have the option '" + e.value +
                                            "': say which with 'choice'");
        return false;
      }
      e.name = scene.choices[static_cast<std::size_t>(c)].name;
    }
  } else if (kind == "set") {
    e.kind = sim::WorldEvent::Kind::kSet;
    const std::optional<std::string> name = f.String("set");
    if (!name) return false;
    e.name = *name;
    if (f.Has("value")) {
      const std::optional<bool> v = f.Bool("value");
      if (!v) return false;
      e.flag = *v;
    }
  } else if (kind == "stain") {
    e.kind = sim::WorldEvent::Kind::kStain;
    const auto p = f.Numbers("stain", 2, -10.0, 10.0);
    if (!p) return false;
    e.position = Vec3((*p)[0], (*p)[1], 0.0);
    if (f.Has("on")) {
      const std::optional<std::string> on = f.String("on");
      if (!on) return false;
      e.name = *on;
    } else {
      int wipeables = 0;
      for (const sim::Body& b : scene.bodies) {
        if (b.wipeable) {
          ++wipeables;
          e.name = b.name;
        }
      }
      if (wipeables != 1) {
        f.Error("stain", wipeables == 0
                             ? "the scene has no wipeable body"
                             : "the scene has several wipeable bodies: say which with 'on'");
        return false;
      }
    }
    if (f.Has("radius")) {
      const auto r = f.Number("radius", 1e-3, 0.2);
      if (!r) return false;
      e.radius = *r;
    }
  } else if (kind == "drop" || kind == "dry" || kind == "enter" || kind == "leave") {
    e.kind = kind == "drop"    ? sim::WorldEvent::Kind::kDrop
             : kind == "dry"   ? sim::WorldEvent::Kind::kDry
             : kind == "enter" ? sim::WorldEvent::Kind::kEnter
                               : sim::WorldEvent::Kind::kLeave;
    const std::optional<std::string> name = f.String(kind);
    if (!name) return false;
    e.name = *name;
  } else if (kind == "push") {
    e.kind = sim::WorldEvent::Kind::kPush;
    const auto force = f.Numbers("push", 3, -200.0, 200.0);
    if (!force) return false;
    e.force = Vec3((*force)[0], (*force)[1], (*force)[2]);
    if (f.Has("duration")) {
      const auto d = f.Number("duration", 1e-3, 10.0);
      if (!d) return false;
      e.duration = *d;
    }
  } else {  // move
    e.kind = sim::WorldEvent::Kind::kMove;
    const std::optional<std::string> name = f.String("move");
    if (!name) return false;
    e.name = *name;
    if (!f.Has("to")) {
      f.Error("move", "a move says where to: to: [x, y, z]");
      return false;
    }
    const auto to = f.Numbers("to", 3, -10.0, 10.0);
    if (!to) return false;
    e.position = Vec3((*to)[0], (*to)[1], (*to)[2]);
    e.duration = 0.0;
    if (f.Has("duration")) {
      const auto d = f.Number("duration", 0.0, 600.0);
      if (!d) return false;
      e.duration = *d;
    }
  }
  std::string why;
  if (!world.Accepts(e, why)) {
    f.Error(kind, why);
    return false;
  }
  return true;
}

std::string EventText(const sim::WorldEvent& e) {
  std::ostringstream s;
  switch (e.kind) {
    case sim::WorldEvent::Kind::kChoose:
      s << "choose " << e.value;
      break;
    case sim::WorldEvent::Kind::kSet:
      s << (e.flag ? "set " : "clear ") << e.name;
      break;
    case sim::WorldEvent::Kind::kStain:
      s << "stain on " << e.name << " at (" << Number(e.position.x()) << ", "
        << Number(e.position.y()) << "), r " << Number(e.radius) << " m";
      break;
    case sim::WorldEvent::Kind::kDrop:
      s << e.name << " dropped";
      break;
    case sim::WorldEvent::Kind::kPush:
      s << "push " << Number(e.force.norm()) << " N for " << Number(e.duration) << " s";
      break;
    case sim::WorldEvent::Kind::kMove:
      s << e.name << " moves to (" << Number(e.position.x()) << ", " << Number(e.position.y())
        << ", " << Number(e.position.z()) << ")";
      break;
    case sim::WorldEvent::Kind::kDry:
      s << e.name << " stops";
      break;
    case sim::WorldEvent::Kind::kEnter:
      s << e.name << " enters";
      break;
    case sim::WorldEvent::Kind::kLeave:
      s << e.name << " leaves";
      break;
  }
  return s.str();
}

std::string EventJson(const sim::WorldEvent& e) {
  std::ostringstream s;
  s << "{\"t\":" << Exact(e.t) << ",";
  const char* kind = sim::EventKindName(e.kind);
  switch (e.kind) {
    case sim::WorldEvent::Kind::kChoose:
      s << "\"choose\":" << Quoted(e.value) << ",\"choice\":" << Quoted(e.name);
      break;
    case sim::WorldEvent::Kind::kSet:
      s << "\"set\":" << Quoted(e.name) << ",\"value\":" << (e.flag ? "true" : "false");
      break;
    case sim::WorldEvent::Kind::kStain:
      s << "\"stain\":[" << Exact(e.position.x()) << "," << Exact(e.position.y())
        << "],\"on\":" << Quoted(e.name) << ",\"radius\":" << Exact(e.radius);
      break;
    case sim::WorldEvent::Kind::kPush:
      s << "\"push\":[" << Exact(e.force.x()) << "," << Exact(e.force.y()) << ","
        << Exact(e.force.z()) << "],\"duration\":" << Exact(e.duration);
      break;
    case sim::WorldEvent::Kind::kMove:
      s << "\"move\":" << Quoted(e.name) << ",\"to\":[" << Exact(e.position.x()) << ","
        << Exact(e.position.y()) << "," << Exact(e.position.z())
        << "],\"duration\":" << Exact(e.duration);
      break;
    default:
      s << "\"" << kind << "\":" << Quoted(e.name);
      break;
  }
  s << "}";
  return s.str();
}

}  // namespace rtlplan::runtime
