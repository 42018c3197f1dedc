#include "rtlplan/runtime/scene_file.h"

#include "rtlplan/core/suggest.h"

#include <set>

#include "rtlplan/motion/motion_planner.h"
#include "rtlplan/yaml/yaml.h"

namespace rtlplan::runtime {
namespace {

constexpr double kCoord = 10.0;  // m
constexpr double kSize = 10.0;   // m
constexpr std::size_t kMaxCells = 4000000;

class SceneLoader {
 public:
  SceneLoader(std::string_view text, const std::string& path,
              const std::vector<yaml::YamlOverride>& overrides)
      : y_(text, path) {
    scene_.source = path;
    y_.SetOverrides(overrides, yaml::YamlOverride::File::kScene);
  }

  Result<sim::Scene> Run() {
    const std::optional<YAML::Node> loaded = y_.Load();
    if (!loaded) return Result<sim::Scene>::Failure(y_.TakeDiagnostics());
    const YAML::Node& root = *loaded;
    if (!root.IsMap()) {
      y_.Error(root.Mark(),
               "a scene is a mapping (scene, bodies, holdables, targets, observations, ...)");
      return Result<sim::Scene>::Failure(y_.TakeDiagnostics());
    }
    y_.CheckKeys(root,
                 {"scene", "workspace", "bodies", "holdables", "timers", "flags", "choices",
                  "people", "targets", "observations", "random"},
                 "the scene");
    if (root["scene"]) scene_.name = y_.String(root["scene"], "scene").value_or("");
    if (root["workspace"]) ReadWorkspace(root["workspace"]);
    // Things first, then what refers to them.
    Each(root["bodies"], "bodies", sim::Scene::kMaxBodies,
         [&](const std::string& name, const YAML::Node& n) {
           if (auto b = ReadBody(name, n)) scene_.bodies.push_back(std::move(*b));
         });
    Each(root["holdables"], "holdables", sim::Scene::kMaxHoldables,
         [&](const std::string& name, const YAML::Node& n) { ReadHoldable(name, n); });
    Each(root["timers"], "timers", 16,
         [&](const std::string& name, const YAML::Node& n) { ReadTimer(name, n); });
    Each(root["flags"], "flags", 16,
         [&](const std::string& name, const YAML::Node& n) { ReadFlag(name, n); });
    Each(root["choices"], "choices", 16,
         [&](const std::string& name, const YAML::Node& n) { ReadChoice(name, n); });
    Each(root["people"], "people", sim::Scene::kMaxPeople,
         [&](const std::string& name, const YAML::Node& n) { ReadPerson(name, n); });
    Each(root["targets"], "targets", 64,
         [&](const std::string& name, const YAML::Node& n) { ReadTarget(name, n); });
    Each(root["observations"], "observations", 64,
         [&](const std::string& name, const YAML::Node& n) { ReadObservation(name, n); });
    if (root["random"]) ReadRandom(root["random"]);
    CheckReferences();
    // The obstacles the motion planner can take.
    int obstacles = 0;
    for (const sim::Body& b : scene_.bodies) obstacles += b.obstacle.has_value();
    for (const sim::Person& p : scene_.people) {
      for (const sim::Body& b : p.bodies) obstacles += b.obstacle.has_value();
    }
    if (obstacles > motion::kMaxBarriers) {
      // Placed on the first obstacle too many (bodies, then people's bodies, as read).
      const YAML::Mark at = obstacle_marks_.size() > static_cast<std::size_t>(motion::kMaxBarriers)
                                ? obstacle_marks_[motion::kMaxBarriers]
                                : root.Mark();
      y_.Error(at, std::to_string(obstacles) + " obstacles; the motion planner takes at most " +
                       std::to_string(motion::kMaxBarriers) + " (this is obstacle " +
                       std::to_string(motion::kMaxBarriers + 1) + ")");
    }
    if (y_.has_errors()) return Result<sim::Scene>::Failure(y_.TakeDiagnostics());
    return Result<sim::Scene>(std::move(scene_), y_.TakeDiagnostics());
  }

 private:
  template <class F>
  void Each(const YAML::Node& n, const char* what, std::size_t max, F&& f) {
    if (!n || n.IsNull()) return;
    if (!n.IsMap()) {
      y_.Error(n.Mark(), std::string("'") + what + "' maps names to their descriptions");
      return;
    }
    if (n.size() > max) {
      y_.Error(n.Mark(), std::string("more than ") + std::to_string(max) + " " + what);
      return;
    }
    for (const auto& kv : n) {
      const std::string name = y_.Key(kv.first);
      if (name.empty() || name.size() > static_cast<std::size_t>(sim::Scene::kMaxNameBytes) ||
          name.find('/') != std::string::npos) {
        y_.Error(kv.first.Mark(), "a name has 1 to 64 characters and no '/'");
        continue;
      }
      if (!names_[what].insert(name).second) {
        y_.Error(kv.first.Mark(),
                 std::string("'") + name + "' is declared twice in '" + what + "'");
        continue;
      }
      where_[std::string(what) + "/" + name] = kv.first.Mark();
      f(name, kv.second);
    }
  }

  std::optional<Vec3> Point(const YAML::Node& n, const char* what, double bound = kCoord) {
    const auto v = y_.Numbers(n, what, 3, -bound, bound);
    if (!v) return std::nullopt;
    return Vec3((*v)[0], (*v)[1], (*v)[2]);
  }
  std::optional<double> Size(const YAML::Node& n, const char* what) {
    const auto v = y_.Number(n, what, 0.0, kSize);
    if (v && *v <= 0) {
      y_.Error(n.Mark(), std::string("'") + what + "' must be positive");
      return std::nullopt;
    }
    return v;
  }
  std::array<float, 4> Color(const YAML::Node& n, std::array<float, 4> otherwise) {
    if (!n) return otherwise;
    if (!n.IsSequence() || (n.size() != 3 && n.size() != 4)) {
      y_.Error(n.Mark(), "'color' is [r, g, b] or [r, g, b, a], each in [0, 1]");
      return otherwise;
    }
    std::array<float, 4> c = {0, 0, 0, 1};
    for (std::size_t i = 0; i < n.size(); ++i) {
      c[i] = static_cast<float>(y_.Number(n[i], "color", 0.0, 1.0).value_or(0.5));
    }
    return c;
  }
  // A [lo, hi] range.
  void Range(const YAML::Node& n, const char* what, double lo, double hi, double out[2]) {
    const auto v = y_.Numbers(n, what, 2, lo, hi);
    if (!v) return;
    if ((*v)[0] > (*v)[1]) {
      y_.Error(n.Mark(), std::string("'") + what + "' is [low, high] with low <= high");
      return;
    }
    out[0] = (*v)[0];
    out[1] = (*v)[1];
  }

  void ReadWorkspace(const YAML::Node& n) {
    if (!n.IsMap()) {
      y_.Error(n.Mark(), "'workspace' is {min: [x, y, z], max: [x, y, z]}");
      return;
    }
    y_.CheckKeys(n, {"min", "max"}, "'workspace'");
    const auto lo = n["min"] ? Point(n["min"], "min") : std::nullopt;
    const auto hi = n["max"] ? Point(n["max"], "max") : std::nullopt;
    if (lo) scene_.workspace_min = *lo;
    if (hi) scene_.workspace_max = *hi;
    if (!(scene_.workspace_min.array() < scene_.workspace_max.array()).all())
      y_.Error(n.Mark(), "the workspace's min must lie below its max on every axis");
  }

  // One of box, plane, sphere, cylinder, capsule, patch.
  std::optional<sim::Shape> ReadShape(const YAML::Node& n, const std::string& owner) {
    static const char* kinds[] = {"box", "plane", "sphere", "cylinder", "capsule", "patch"};
    const char* kind = nullptr;
    for (const char* k : kinds) {
      if (!n[k]) continue;
      if (kind != nullptr) {
        y_.Error(n[k].Mark(), "'" + owner + "' has two shapes ('" + kind + "' and '" + k + "')");
        return std::nullopt;
      }
      kind = k;
    }
    if (kind == nullptr) {
      y_.Error(n.Mark(),
               "'" + owner + "' needs a shape: box, plane, sphere, cylinder, capsule or patch");
      return std::nullopt;
    }
    const YAML::Node& g = n[kind];
    if (!g.IsMap()) {
      y_.Error(g.Mark(), std::string("'") + kind + "' is a mapping of its dimensions");
      return std::nullopt;
    }
    sim::Shape s;
    const std::string k = kind;
    bool ok = true;
    auto need = [&](const char* key) {
      if (g[key]) return true;
      y_.Error(g.Mark(), "'" + k + "' needs '" + key + "'");
      ok = false;
      return false;
    };
    if (k == "box") {
      y_.CheckKeys(g, {"center", "half"}, "'box'");
      s.kind = sim::Shape::Kind::kBox;
      if (need("center")) s.center = Point(g["center"], "center").value_or(Vec3::Zero());
      if (need("half")) {
        const auto h = Point(g["half"], "half", kSize);
        if (h && (h->array() > 0).all()) {
          s.half = *h;
        } else {
          y_.Error(g["half"].Mark(), "'half' holds three positive half extents");
          ok = false;
        }
      }
    } else if (k == "plane") {
      y_.CheckKeys(g, {"point", "normal"}, "'plane'");
      s.kind = sim::Shape::Kind::kPlane;
      if (need("point")) s.center = Point(g["point"], "point").value_or(Vec3::Zero());
      if (need("normal")) {
        const auto v = Point(g["normal"], "normal");
        if (v && v->norm() > 1e-9) {
          s.axis = v->normalized();
        } else {
          y_.Error(g["normal"].Mark(), "'normal' must not be zero");
          ok = false;
        }
      }
    } else if (k == "sphere") {
      y_.CheckKeys(g, {"center", "radius"}, "'sphere'");
      s.kind = sim::Shape::Kind::kSphere;
      if (need("center")) s.center = Point(g["center"], "center").value_or(Vec3::Zero());
      if (need("radius")) s.radius = Size(g["radius"], "radius").value_or(0.01);
    } else if (k == "cylinder" || k == "capsule") {
      y_.CheckKeys(g, {"center", "axis", "radius", "half_length"}, "'" + k + "'");
      s.kind = k == "cylinder" ? sim::Shape::Kind::kCylinder : sim::Shape::Kind::kCapsule;
      if (need("center")) s.center = Point(g["center"], "center").value_or(Vec3::Zero());
      if (need("axis")) {
        const auto v = Point(g["axis"], "axis");
        if (v && v->norm() > 1e-9) {
          s.axis = v->normalized();
        } else {
          y_.Error(g["axis"].Mark(), "'axis' must not be zero");
          ok = false;
        }
      }
      if (need("radius")) s.radius = Size(g["radius"], "radius").value_or(0.01);
      if (need("half_length")) s.half_length = Size(g["half_length"], "half_length").value_or(0.01);
    } else {
      y_.CheckKeys(g, {"center", "half", "curvature"}, "'patch'");
      s.kind = sim::Shape::Kind::kPatch;
      if (need("center")) s.center = Point(g["center"], "center").value_or(Vec3::Zero());
      if (need("half")) {
        const auto h = y_.Numbers(g["half"], "half", 2, 0.0, kSize);
        if (h && (*h)[0] > 0 && (*h)[1] > 0) {
          s.half = Vec3((*h)[0], (*h)[1], 0.0);
        } else {
          y_.Error(g["half"].Mark(), "'half' holds two positive half extents [x, y]");
          ok = false;
        }
      }
      if (g["curvature"]) {
        if (const auto c = y_.Numbers(g["curvature"], "curvature", 2, -100.0, 100.0)) {
          s.curvature_x = (*c)[0];
          s.curvature_y = (*c)[1];
        }
      }
    }
    if (!ok) return std::nullopt;
    return s;
  }

  std::optional<sim::Body> ReadBody(const std::string& name, const YAML::Node& n) {
    if (!n.IsMap()) {
      y_.Error(n.Mark(), "body '" + name + "' is a mapping: a shape and its flags");
      return std::nullopt;
    }
    y_.CheckKeys(n,
                 {"box", "plane", "sphere", "cylinder", "capsule", "patch", "color", "contact",
                  "wipeable", "obstacle", "mujoco"},
                 "body '" + name + "'");
    sim::Body b;
    b.name = name;
    const auto shape = ReadShape(n, name);
    if (!shape) return std::nullopt;
    b.shape = *shape;
    b.rgba = Color(n["color"], b.rgba);
    if (n["contact"]) b.contact = y_.Bool(n["contact"], "contact").value_or(false);
    if (n["wipeable"]) {
      const YAML::Node& w = n["wipeable"];
      sim::Wipeable wp;
      if (w.IsMap()) {
        y_.CheckKeys(w, {"cell", "pad_radius", "remove_below", "latency", "contact_force"},
                     "'wipeable'");
        if (w["cell"]) wp.cell = y_.Number(w["cell"], "cell", 1e-3, 0.1).value_or(wp.cell);
        if (w["pad_radius"])
          wp.pad_radius =
              y_.Number(w["pad_radius"], "pad_radius", 1e-3, 0.5).value_or(wp.pad_radius);
        if (w["remove_below"])
          wp.remove_below =
              y_.Number(w["remove_below"], "remove_below", 0.0, 1.0).value_or(wp.remove_below);
        if (w["latency"])
          wp.latency = y_.Number(w["latency"], "latency", 0.0, 60.0).value_or(wp.latency);
        if (w["contact_force"])
          wp.contact_force = y_.Number(w["contact_force"], "contact_force", 0.0, 1000.0)
                                 .value_or(wp.contact_force);
      } else if (!(w.IsScalar() && y_.Bool(w, "wipeable").value_or(false))) {
        y_.Error(w.Mark(), "'wipeable' is true or {cell, pad_radius, remove_below, latency}");
      }
      if (b.shape.kind != sim::Shape::Kind::kBox && b.shape.kind != sim::Shape::Kind::kPatch) {
        y_.Error(w.Mark(), "only a box's or a patch's top can be wiped");
      } else if (!b.contact) {
        y_.Error(w.Mark(), "a wipeable body must be a contact surface (contact: true)");
      } else {
        const double cells = (2 * b.shape.half.x() / wp.cell) * (2 * b.shape.half.y() / wp.cell);
        if (cells > static_cast<double>(kMaxCells)) {
          y_.Error(w.Mark(),
                   "its coverage map would have " + std::to_string(static_cast<long long>(cells)) +
                       " cells; at most " + std::to_string(kMaxCells) + " (a larger cell)");
        }
      }
      b.wipeable = wp;
    }
    if (n["obstacle"]) {
      const YAML::Node& o = n["obstacle"];
      if (o.IsMap()) {
        y_.CheckKeys(o, {"margin"}, "'obstacle'");
        b.obstacle = o["margin"] ? y_.Number(o["margin"], "margin", -1.0, 1.0).value_or(0.0) : 0.0;
        obstacle_marks_.push_back(o.Mark());
      } else if (y_.Bool(o, "obstacle").value_or(false)) {
        b.obstacle = 0.0;
        obstacle_marks_.push_back(o.Mark());
      }
      if (b.obstacle && b.shape.kind == sim::Shape::Kind::kPatch)
        y_.Error(o.Mark(), "a patch cannot be an obstacle (give a plane or a box under it)");
    }
    if (n["mujoco"]) {
      const YAML::Node& m = n["mujoco"];
      if (!m.IsMap()) {
        y_.Error(m.Mark(), "'mujoco' is the collision shape MuJoCo uses instead, e.g. {box: ...}");
      } else if (auto s = ReadShape(m, name + " (mujoco)")) {
        if (s->kind == sim::Shape::Kind::kPatch) {
          y_.Error(m.Mark(), "MuJoCo has no patch: give a box, sphere, cylinder or capsule");
        } else {
          b.mujoco_shape = *s;
        }
      }
    } else if (b.shape.kind == sim::Shape::Kind::kPatch && b.contact) {
      y_.Warning(
          n.Mark(),
          "body '" + name +
              "' is a patch: without 'mujoco:' it has no collision shape on the MuJoCo plant");
    }
    return b;
  }

  void ReadHoldable(const std::string& name, const YAML::Node& n) {
    sim::Holdable h;
    h.name = name;
    if (!n.IsMap()) {
      if (!n.IsNull()) y_.Error(n.Mark(), "holdable '" + name + "' is a mapping");
      scene_.holdables.push_back(h);
      return;
    }
    y_.CheckKeys(n,
                 {"size", "color", "held", "at", "drop_force", "throw", "lands_on", "picked_by",
                  "pickup_delay", "handed_to", "restock"},
                 "holdable '" + name + "'");
    if (n["size"]) {
      if (const auto s = Point(n["size"], "size", kSize)) h.half = *s;
    }
    h.rgba = Color(n["color"], h.rgba);
    if (n["held"]) h.held = y_.Bool(n["held"], "held").value_or(true);
    if (n["at"]) h.position = Point(n["at"], "at").value_or(Vec3::Zero());
    if (n["drop_force"])
      h.drop_force = y_.Number(n["drop_force"], "drop_force", 0.0, 1000.0).value_or(h.drop_force);
    if (n["throw"])
      h.throw_distance = y_.Number(n["throw"], "throw", 0.0, 2.0).value_or(h.throw_distance);
    if (n["lands_on"]) Ref(n["lands_on"], "bodies", h.lands_on);
    if (n["picked_by"]) Ref(n["picked_by"], "targets", h.picked_by);
    if (n["pickup_delay"])
      h.pickup_delay =
          y_.Number(n["pickup_delay"], "pickup_delay", 0.0, 60.0).value_or(h.pickup_delay);
    if (n["handed_to"]) Ref(n["handed_to"], "people", h.handed_to);
    if (n["restock"]) h.restock = Point(n["restock"], "restock");
    scene_.holdables.push_back(h);
  }

  void ReadTimer(const std::string& name, const YAML::Node& n) {
    sim::Timer t;
    t.name = name;
    if (!n.IsMap()) {
      y_.Error(n.Mark(),
               "timer '" + name + "' is {duration: S, running: BOOL, started_by: TARGET}");
      return;
    }
    y_.CheckKeys(n, {"duration", "running", "started_by"}, "timer '" + name + "'");
    if (n["duration"]) {
      const auto d = y_.Number(n["duration"], "duration", 0.0, 3600.0);
      if (d && *d <= 0) {
        y_.Error(n["duration"].Mark(), "'duration' must be positive");
      } else if (d) {
        t.duration = *d;
      }
    }
    if (n["running"]) t.running = y_.Bool(n["running"], "running").value_or(false);
    if (n["started_by"]) Ref(n["started_by"], "targets", t.started_by);
    scene_.timers.push_back(t);
  }

  void ReadFlag(const std::string& name, const YAML::Node& n) {
    sim::Flag f;
    f.name = name;
    if (n.IsMap()) {
      y_.CheckKeys(n, {"value", "set_by", "cleared_by"}, "flag '" + name + "'");
      if (n["value"]) f.value = y_.Bool(n["value"], "value").value_or(false);
      if (n["set_by"]) Ref(n["set_by"], "targets", f.set_by);
      if (n["cleared_by"]) Ref(n["cleared_by"], "targets", f.cleared_by);
    } else if (!n.IsNull()) {
      f.value = y_.Bool(n, "flag").value_or(false);
    }
    scene_.flags.push_back(f);
  }

  void ReadChoice(const std::string& name, const YAML::Node& n) {
    sim::Choice c;
    c.name = name;
    if (!n.IsMap() || !n["options"] || !n["options"].IsSequence() || n["options"].size() < 2 ||
        n["options"].size() > 16) {
      y_.Error(n.Mark(), "choice '" + name + "' is {options: [A, B, ...] (2 to 16), initial: A}");
      return;
    }
    y_.CheckKeys(n, {"options", "initial"}, "choice '" + name + "'");
    std::set<std::string> seen;
    for (const auto& o : n["options"]) {
      const std::string v = y_.Name(o, "option").value_or("");
      if (v.empty() || !seen.insert(v).second) {
        y_.Error(o.Mark(), "options are distinct non-empty names");
        continue;
      }
      c.options.push_back(v);
    }
    c.initial = c.options.empty() ? "" : c.options[0];
    if (n["initial"]) {
      const std::string v = y_.Name(n["initial"], "initial").value_or("");
      if (!seen.count(v)) {
        y_.Error(n["initial"].Mark(), "'initial' must be one of the options");
      } else {
        c.initial = v;
      }
    }
    scene_.choices.push_back(c);
  }

  void ReadPerson(const std::string& name, const YAML::Node& n) {
    sim::Person p;
    p.name = name;
    if (!n.IsMap()) {
      y_.Error(n.Mark(),
               "person '" + name + "' is {bodies: {...}, present, served_by, leaves_after}");
      return;
    }
    y_.CheckKeys(n, {"bodies", "present", "served_by", "leaves_after"}, "person '" + name + "'");
    if (n["present"]) p.present = y_.Bool(n["present"], "present").value_or(false);
    if (n["served_by"]) Ref(n["served_by"], "targets", p.served_by);
    if (n["leaves_after"])
      p.leaves_after =
          y_.Number(n["leaves_after"], "leaves_after", 0.0, 3600.0).value_or(p.leaves_after);
    const std::string scope = "people/" + name + "/bodies";
    Each(n["bodies"], scope.c_str(), sim::Scene::kMaxPersonBodies,
         [&](const std::string& part, const YAML::Node& b) {
           if (auto body = ReadBody(part, b)) {
             if (body->contact || body->wipeable) {
               y_.Error(b.Mark(), "a person's body is not a contact surface");
               return;
             }
             p.bodies.push_back(std::move(*body));
           }
         });
    if (p.bodies.empty()) y_.Error(n.Mark(), "person '" + name + "' needs at least one body");
    scene_.people.push_back(std::move(p));
  }

  void ReadTarget(const std::string& name, const YAML::Node& n) {
    sim::Target t;
    t.name = name;
    if (n.IsSequence()) {
      t.kind = sim::Target::Kind::kPoint;
      t.point = Point(n, "target").value_or(Vec3::Zero());
      scene_.targets.push_back(t);
      return;
    }
    if (!n.IsMap()) {
      y_.Error(n.Mark(), "target '" + name +
                             "' is [x, y, z] or {point | stain | holdable | person: ..., offset}");
      return;
    }
    y_.CheckKeys(n, {"point", "stain", "holdable", "person", "body", "offset"},
                 "target '" + name + "'");
    int kinds = 0;
    if (n["point"]) {
      ++kinds;
      t.kind = sim::Target::Kind::kPoint;
      t.point = Point(n["point"], "point").value_or(Vec3::Zero());
    }
    if (n["stain"]) {
      ++kinds;
      t.kind = sim::Target::Kind::kStain;
      Ref(n["stain"], "bodies", t.of);
    }
    if (n["holdable"]) {
      ++kinds;
      t.kind = sim::Target::Kind::kHoldable;
      Ref(n["holdable"], "holdables", t.of);
    }
    if (n["person"]) {
      ++kinds;
      t.kind = sim::Target::Kind::kPersonBody;
      Ref(n["person"], "people", t.of);
      if (n["body"]) t.body = y_.Name(n["body"], "body").value_or("");
      pending_person_bodies_.push_back({t.of, t.body, n["body"] ? n["body"].Mark() : n.Mark()});
    }
    if (kinds != 1) {
      y_.Error(n.Mark(), "target '" + name + "' is one of point, stain, holdable or person");
      return;
    }
    if (n["offset"]) t.offset = Point(n["offset"], "offset").value_or(Vec3::Zero());
    scene_.targets.push_back(t);
  }

  void ReadObservation(const std::string& name, const YAML::Node& n) {
    sim::Observation o;
    o.name = name;
    if (!n.IsMap()) {
      y_.Error(n.Mark(), "observation '" + name +
                             "' is {near | holding | dirty | timer | expired | flag | choice | "
                             "present | inside: ...}");
      return;
    }
    y_.CheckKeys(n,
                 {"near", "within", "holding", "dirty", "timer", "expired", "flag", "choice", "is",
                  "present", "inside", "min", "max", "latency", "leave", "debounce"},
                 "observation '" + name + "'");
    struct Kind {
      const char* key;
      sim::Observation::Kind kind;
      const char* scope;
    };
    static const Kind kinds[] = {
        {"near", sim::Observation::Kind::kNear, "targets"},
        {"holding", sim::Observation::Kind::kHolding, "holdables"},
        {"dirty", sim::Observation::Kind::kDirty, "bodies"},
        {"timer", sim::Observation::Kind::kTimer, "timers"},
        {"expired", sim::Observation::Kind::kExpired, "timers"},
        {"flag", sim::Observation::Kind::kFlag, "flags"},
        {"choice", sim::Observation::Kind::kChoice, "choices"},
        {"present", sim::Observation::Kind::kPresent, "people"},
        {"inside", sim::Observation::Kind::kInside, "people"},
    };
    int found = 0;
    for (const Kind& k : kinds) {
      if (!n[k.key]) continue;
      ++found;
      o.kind = k.kind;
      if (k.kind == sim::Observation::Kind::kInside) {
        const std::string v = y_.Name(n[k.key], "inside").value_or("");
        const std::size_t slash = v.find('/');
        o.of = v.substr(0, slash);
        o.body = slash == std::string::npos ? "" : v.substr(slash + 1);
        refs_.push_back({"people", o.of, n[k.key].Mark()});
        pending_person_bodies_.push_back({o.of, o.body, n[k.key].Mark()});
      } else {
        Ref(n[k.key], k.scope, o.of);
      }
    }
    if (found != 1) {
      y_.Error(n.Mark(), "observation '" + name +
                             "' has one provider (near, holding, dirty, timer, expired, flag, "
                             "choice, present, inside)");
      return;
    }
    if (o.kind == sim::Observation::Kind::kNear) {
      o.within = n["within"] ? Size(n["within"], "within").value_or(o.within) : o.within;
      // Hysteresis: on within `within`, off only beyond `leave` (default twice as far), so
      // that a motion run on arrival does not carry the tool across one radius and back.
      o.leave = 2.0 * o.within;
      if (n["leave"]) {
        o.leave = Size(n["leave"], "leave").value_or(o.leave);
        if (o.leave < o.within) {
          y_.Error(n["leave"].Mark(), "'leave' (" + n["leave"].Scalar() +
                                          " m) is where a near observation turns off again: at "
                                          "least its 'within' (" +
                                          std::to_string(o.within) + " m)");
          o.leave = o.within;
        }
      }
    } else {
      for (const char* key : {"within", "leave"}) {
        if (n[key])
          y_.Error(n[key].Mark(), std::string("'") + key + "' is for near observations only");
      }
    }
    if (o.kind == sim::Observation::Kind::kChoice) {
      if (!n["is"]) {
        y_.Error(n.Mark(), "a choice observation says which option: {choice: NAME, is: OPTION}");
      } else {
        o.option = y_.Name(n["is"], "is").value_or("");
        pending_options_.push_back({o.of, o.option, n["is"].Mark()});
      }
    }
    if (o.kind == sim::Observation::Kind::kInside) {
      if (!n["min"] || !n["max"]) {
        y_.Error(n.Mark(),
                 "an 'inside' observation gives the region: min: [x, y, z], max: [x, y, z]");
      } else {
        o.min = Point(n["min"], "min").value_or(Vec3::Zero());
        o.max = Point(n["max"], "max").value_or(Vec3::Zero());
      }
    }
    if (n["latency"]) o.latency = y_.Number(n["latency"], "latency", 0.0, 60.0).value_or(0.0);
    if (n["debounce"]) o.debounce = y_.Number(n["debounce"], "debounce", 0.0, 60.0).value_or(0.0);
    scene_.observations.push_back(o);
  }

  void ReadRandom(const YAML::Node& n) {
    if (!n.IsMap()) {
      y_.Error(n.Mark(), "'random' gives the parameters of random events per kind");
      return;
    }
    y_.CheckKeys(n, {"stain", "push", "choose", "drop", "set", "enter", "dry", "move"}, "'random'");
    sim::RandomKinds& r = scene_.random;
    if (const YAML::Node& s = n["stain"]) {
      where_["random/stain"] = s.Mark();
      if (s.IsMap()) {
        y_.CheckKeys(s, {"on", "radius", "inset"}, "'random: stain'");
        if (s["on"]) Ref(s["on"], "bodies", r.stain_on);
        if (s["radius"]) Range(s["radius"], "radius", 1e-3, 1.0, r.stain_radius);
        if (s["inset"])
          r.stain_inset = y_.Number(s["inset"], "inset", 0.0, 1.0).value_or(r.stain_inset);
      } else {
        Ref(s, "bodies", r.stain_on);
      }
    }
    if (const YAML::Node& p = n["push"]) {
      if (!p.IsMap()) {
        y_.Error(p.Mark(), "'push' is {force: [lo, hi], up: [lo, hi], duration: [lo, hi]}");
      } else {
        y_.CheckKeys(p, {"force", "up", "duration"}, "'random: push'");
        if (p["force"]) Range(p["force"], "force", 0.0, 200.0, r.push_force);
        if (p["up"]) Range(p["up"], "up", -200.0, 200.0, r.push_up);
        if (p["duration"]) Range(p["duration"], "duration", 1e-3, 10.0, r.push_duration);
      }
    }
    if (n["choose"]) Ref(n["choose"], "choices", r.choose);
    if (n["drop"]) Ref(n["drop"], "holdables", r.drop);
    // set: FLAG | {flag, hold: [lo, hi] | none} | a list of those.
    if (const YAML::Node& s = n["set"]) {
      auto one = [&](const YAML::Node& e) {
        sim::RandomKinds::Set set;
        if (e.IsMap()) {
          y_.CheckKeys(e, {"flag", "hold"}, "'random: set'");
          if (!e["flag"])
            y_.Error(e.Mark(), "'random: set' names its flag: {flag: NAME, hold: [lo, hi]}");
          if (e["flag"]) Ref(e["flag"], "flags", set.flag);
          if (e["hold"] && e["hold"].IsScalar() && e["hold"].Scalar() == "none") {
            set.hold[0] = set.hold[1] = -1.0;
          } else if (e["hold"]) {
            Range(e["hold"], "hold", 0.0, 3600.0, set.hold);
          }
        } else {
          Ref(e, "flags", set.flag);
        }
        r.sets.push_back(set);
      };
      if (s.IsSequence()) {
        if (s.size() > 16) y_.Error(s.Mark(), "'random: set' lists at most 16 flags");
        for (std::size_t i = 0; i < s.size() && i < 16; ++i) one(s[i]);
      } else {
        one(s);
      }
    }
    // enter: PERSON | {person, stay: [lo, hi]}.
    if (const YAML::Node& e = n["enter"]) {
      if (e.IsMap()) {
        y_.CheckKeys(e, {"person", "stay"}, "'random: enter'");
        if (!e["person"])
          y_.Error(e.Mark(), "'random: enter' names the person: {person: NAME, stay: [lo, hi]}");
        if (e["person"]) Ref(e["person"], "people", r.enter);
        if (e["stay"]) Range(e["stay"], "stay", 0.0, 3600.0, r.stay);
      } else {
        Ref(e, "people", r.enter);
      }
    }
    if (n["dry"]) Ref(n["dry"], "timers", r.expire);
    // move: a list of {body: NAME | PERSON/BODY, min, max, duration: [lo, hi]}.
    if (const YAML::Node& m = n["move"]) {
      if (!m.IsSequence() && !m.IsMap()) {
        y_.Error(m.Mark(),
                 "'random: move' is {body: NAME, min: [x, y, z], max: [x, y, z], duration: [lo, "
                 "hi]} or a list of them");
      }
      const std::size_t count = m.IsSequence() ? m.size() : 1;
      if (count > 16) y_.Error(m.Mark(), "'random: move' lists at most 16 bodies");
      for (std::size_t i = 0; i < count && i < 16 && (m.IsMap() || m.IsSequence()); ++i) {
        const YAML::Node e = m.IsSequence() ? m[i] : m;
        if (!e.IsMap() || !e["body"] || !e["min"] || !e["max"]) {
          y_.Error(
              e.Mark(),
              "a random move is {body: NAME, min: [x, y, z], max: [x, y, z], duration: [lo, hi]}");
          continue;
        }
        y_.CheckKeys(e, {"body", "min", "max", "duration"}, "'random: move'");
        sim::RandomKinds::Move mv;
        mv.body = y_.Name(e["body"], "body").value_or("");
        pending_movables_.push_back({mv.body, "", e["body"].Mark()});
        mv.min = Point(e["min"], "min").value_or(Vec3::Zero());
        mv.max = Point(e["max"], "max").value_or(Vec3::Zero());
        if (!(mv.min.array() <= mv.max.array()).all())
          y_.Error(e["max"].Mark(), "the move's min must not lie above its max on any axis");
        if (e["duration"]) Range(e["duration"], "duration", 0.0, 600.0, mv.duration);
        r.moves.push_back(mv);
      }
    }
  }

  // A reference by name to something of `scope`, checked once everything is read.
  void Ref(const YAML::Node& n, const char* scope, std::string& out) {
    out = y_.String(n, scope).value_or("");
    refs_.push_back({scope, out, n.Mark()});
  }

  void CheckReferences() {
    for (const auto& [scope, name, mark] : refs_) {
      if (names_[scope].count(name)) continue;
      std::string list;
      std::vector<std::string> names;
      for (const std::string& k : names_[scope]) {
        list += (list.empty() ? "" : ", ") + k;
        names.push_back(k);
      }
      y_.Error(mark, "'" + name + "' is not one of the scene's " + scope +
                         (list.empty() ? " (it has none)" : " (" + list + ")") +
                         DidYouMean(name, names));
    }
    for (const auto& [person, body, mark] : pending_person_bodies_) {
      const int p = scene_.PersonIndex(person);
      if (p < 0) continue;
      const auto& bodies = scene_.people[static_cast<std::size_t>(p)].bodies;
      const std::string wanted = body.empty() && bodies.size() == 1 ? bodies[0].name : body;
      bool ok = false;
      for (const sim::Body& b : bodies) ok = ok || b.name == wanted;
      if (!ok) y_.Error(mark, "person '" + person + "' has no body '" + body + "'");
    }
    for (const auto& [name, unused, mark] : pending_movables_) {
      if (scene_.BodyIndex(name) >= 0) continue;
      const std::size_t slash = name.find('/');
      const int p = scene_.PersonIndex(name.substr(0, slash));
      bool ok = false;
      if (p >= 0) {
        const auto& bodies = scene_.people[static_cast<std::size_t>(p)].bodies;
        if (slash == std::string::npos) {
          ok = bodies.size() == 1;
        } else {
          for (const sim::Body& b : bodies) ok = ok || b.name == name.substr(slash + 1);
        }
      }
      if (!ok)
        y_.Error(mark, "'" + name +
                           "' is neither a body of the scene nor PERSON/BODY of one of its people");
    }
    for (const auto& [choice, option, mark] : pending_options_) {
      const int c = scene_.ChoiceIndex(choice);
      if (c < 0) continue;
      const auto& opts = scene_.choices[static_cast<std::size_t>(c)].options;
      if (std::find(opts.begin(), opts.end(), option) == opts.end())
        y_.Error(mark, "choice '" + choice + "' has no option '" + option + "'");
    }
    // Targets of people with one body name it implicitly.
    for (sim::Target& t : scene_.targets) {
      if (t.kind != sim::Target::Kind::kPersonBody || !t.body.empty()) continue;
      const int p = scene_.PersonIndex(t.of);
      if (p >= 0 && scene_.people[static_cast<std::size_t>(p)].bodies.size() == 1)
        t.body = scene_.people[static_cast<std::size_t>(p)].bodies[0].name;
    }
    for (sim::Observation& o : scene_.observations) {
      if (o.kind != sim::Observation::Kind::kInside || !o.body.empty()) continue;
      const int p = scene_.PersonIndex(o.of);
      if (p >= 0 && scene_.people[static_cast<std::size_t>(p)].bodies.size() == 1)
        o.body = scene_.people[static_cast<std::size_t>(p)].bodies[0].name;
    }
    // A wipeable body for stain targets and observations.
    for (const sim::Target& t : scene_.targets) {
      if (t.kind != sim::Target::Kind::kStain) continue;
      const int b = scene_.BodyIndex(t.of);
      if (b >= 0 && !scene_.bodies[static_cast<std::size_t>(b)].wipeable)
        y_.Error(where_["targets/" + t.name],
                 "target '" + t.name + "': body '" + t.of + "' is not wipeable");
    }
    for (const sim::Observation& o : scene_.observations) {
      if (o.kind != sim::Observation::Kind::kDirty) continue;
      const int b = scene_.BodyIndex(o.of);
      if (b >= 0 && !scene_.bodies[static_cast<std::size_t>(b)].wipeable)
        y_.Error(where_["observations/" + o.name],
                 "observation '" + o.name + "': body '" + o.of + "' is not wipeable");
    }
    if (!scene_.random.stain_on.empty()) {
      const int b = scene_.BodyIndex(scene_.random.stain_on);
      if (b >= 0 && !scene_.bodies[static_cast<std::size_t>(b)].wipeable)
        y_.Error(where_["random/stain"],
                 "random stains: body '" + scene_.random.stain_on + "' is not wipeable");
    }
  }

  struct Reference {
    std::string scope, name;
    YAML::Mark mark;
  };
  struct Pending {
    std::string a, b;
    YAML::Mark mark;
  };
  yaml::YamlReader y_;
  sim::Scene scene_;
  std::map<std::string, std::set<std::string>> names_;
  std::map<std::string, YAML::Mark> where_;
  std::vector<Reference> refs_;
  std::vector<YAML::Mark> obstacle_marks_;  // where each obstacle is declared, in order
  std::vector<Pending> pending_person_bodies_, pending_options_, pending_movables_;
};

}  // namespace

Result<sim::Scene> LoadScene(std::string_view yaml, const std::string& path,
                             const std::vector<yaml::YamlOverride>& overrides) {
  return SceneLoader(yaml, path, overrides).Run();
}

Result<sim::Scene> LoadSceneFile(const std::string& path,
                                 const std::vector<yaml::YamlOverride>& overrides) {
  std::string text;
  std::vector<Diagnostic> diags;
  if (!yaml::ReadTextFile(path, text, diags)) return Result<sim::Scene>::Failure(std::move(diags));
  return LoadScene(text, path, overrides);
}

}  // namespace rtlplan::runtime
