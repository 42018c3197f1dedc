// The world of a scene: geometry helpers, and SceneWorld, which simulates the
// scene's bodies and objects for the closed loop (scene_world.h).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "rtlplan/sim/scene_world.h"

namespace rtlplan::sim {

// --- Scene lookups -------------------------------------------------------------

namespace {

// Where things out of the scene are (a person not present, an object handed away).
constexpr double kAway = 100.0;

template <class T>
int IndexByName(const std::vector<T>& v, const std::string& name) noexcept {
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (v[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace

int Scene::BodyIndex(const std::string& n) const noexcept { return IndexByName(bodies, n); }
int Scene::HoldableIndex(const std::string& n) const noexcept { return IndexByName(holdables, n); }
int Scene::TimerIndex(const std::string& n) const noexcept { return IndexByName(timers, n); }
int Scene::FlagIndex(const std::string& n) const noexcept { return IndexByName(flags, n); }
int Scene::ChoiceIndex(const std::string& n) const noexcept { return IndexByName(choices, n); }
int Scene::PersonIndex(const std::string& n) const noexcept { return IndexByName(people, n); }
int Scene::TargetIndex(const std::string& n) const noexcept { return IndexByName(targets, n); }
int Scene::ObservationIndex(const std::string& n) const noexcept {
  return IndexByName(observations, n);
}
int Scene::ChoiceWithOption(const std::string& option) const noexcept {
  int found = -1;
  for (std::size_t i = 0; i < choices.size(); ++i) {
    if (std::find(choices[i].options.begin(), choices[i].options.end(), option) !=
        choices[i].options.end()) {
      if (found >= 0) return -1;
      found = static_cast<int>(i);
    }
  }
  return found;
}

const char* EventKindName(WorldEvent::Kind kind) noexcept {
  switch (kind) {
    case WorldEvent::Kind::kChoose:
      return "choose";
    case WorldEvent::Kind::kSet:
      return "set";
    case WorldEvent::Kind::kStain:
      return "stain";
    case WorldEvent::Kind::kDrop:
      return "drop";
    case WorldEvent::Kind::kPush:
      return "push";
    case WorldEvent::Kind::kMove:
      return "move";
    case WorldEvent::Kind::kDry:
      return "dry";
    case WorldEvent::Kind::kEnter:
      return "enter";
    case WorldEvent::Kind::kLeave:
      return "leave";
  }
  return "?";
}

// --- Geometry --------------------------------------------------------------------

double TopOf(const Shape& s) noexcept {
  switch (s.kind) {
    case Shape::Kind::kBox:
      return s.center.z() + s.half.z();
    case Shape::Kind::kPlane:
    case Shape::Kind::kPatch:
      return s.center.z();
    case Shape::Kind::kSphere:
    case Shape::Kind::kCylinder:
    case Shape::Kind::kCapsule:
      return s.center.z() + s.radius;
  }
  return s.center.z();
}

namespace {

// The closest point to x on a cylinder's or capsule's axis segment, and the
// coordinate along the axis.
Vec3 OnAxis(const Shape& s, const Vec3& x, double& along) noexcept {
  along = (x - s.center).dot(s.axis);
  return s.center + std::clamp(along, -s.half_length, s.half_length) * s.axis;
}

// A patch's height and slope at (x, y).
double PatchHeight(const Shape& s, const Vec3& x, Vec3& gradient) noexcept {
  const double dx = x.x() - s.center.x(), dy = x.y() - s.center.y();
  gradient = Vec3(2 * s.curvature_x * dx, 2 * s.curvature_y * dy, 0.0);
  return s.center.z() + s.curvature_x * dx * dx + s.curvature_y * dy * dy;
}

// Whether x lies over the xy extent of a box or a patch.
bool Over(const Shape& s, const Vec3& x) noexcept {
  return std::abs(x.x() - s.center.x()) <= s.half.x() &&
         std::abs(x.y() - s.center.y()) <= s.half.y();
}

}  // namespace

// Contact surfaces are worked from outside: a box by its top face (over its
// extent), a cylinder by its mantle (within its length), a patch by its surface
// (over its extent); elsewhere the distance is 1 m (no contact).
double SignedDistance(const Shape& s, const Vec3& x) noexcept {
  switch (s.kind) {
    case Shape::Kind::kBox:
      return Over(s, x) ? x.z() - TopOf(s) : 1.0;
    case Shape::Kind::kPlane:
      return s.axis.dot(x - s.center);
    case Shape::Kind::kSphere:
      return (x - s.center).norm() - s.radius;
    case Shape::Kind::kCylinder: {
      double along = 0;
      const Vec3 p = OnAxis(s, x, along);
      return std::abs(along) <= s.half_length ? (x - p).norm() - s.radius : 1.0;
    }
    case Shape::Kind::kCapsule: {
      double along = 0;
      return (x - OnAxis(s, x, along)).norm() - s.radius;
    }
    case Shape::Kind::kPatch: {
      if (!Over(s, x)) return 1.0;
      Vec3 g;
      const double h = PatchHeight(s, x, g);
      return (x.z() - h) / std::sqrt(1.0 + g.squaredNorm());
    }
  }
  return 1.0;
}

double SolidDistance(const Shape& s, const Vec3& x) noexcept {
  switch (s.kind) {
    case Shape::Kind::kSphere:
      return (x - s.center).norm() - s.radius;
    case Shape::Kind::kCylinder:
    case Shape::Kind::kCapsule: {
      double along = 0;
      return (x - OnAxis(s, x, along)).norm() - s.radius;
    }
    case Shape::Kind::kBox:
      return ((x - s.center).cwiseAbs() - s.half).cwiseMax(0.0).norm();
    default:
      return SignedDistance(s, x);
  }
}

Vec3 OutwardNormal(const Shape& s, const Vec3& x) noexcept {
  switch (s.kind) {
    case Shape::Kind::kBox:
      return Vec3::UnitZ();
    case Shape::Kind::kPlane:
      return s.axis;
    case Shape::Kind::kSphere: {
      const Vec3 d = x - s.center;
      return d.norm() > 1e-12 ? Vec3(d.normalized()) : Vec3(Vec3::UnitZ());
    }
    case Shape::Kind::kCylinder:
    case Shape::Kind::kCapsule: {
      double along = 0;
      const Vec3 d = x - OnAxis(s, x, along);
      return d.norm() > 1e-12 ? Vec3(d.normalized()) : Vec3(Vec3::UnitZ());
    }
    case Shape::Kind::kPatch: {
      Vec3 g;
      PatchHeight(s, x, g);
      return Vec3(Vec3(-g.x(), -g.y(), 1.0).normalized());
    }
  }
  return Vec3::UnitZ();
}

namespace {

WorldVisual VisualOf(const Shape& s, std::size_t index, const std::array<float, 4>& rgba,
                     WorldVisual::Role role) noexcept {
  WorldVisual v;
  v.role = role;
  v.index = static_cast<std::uint16_t>(index);
  v.position = s.center;
  for (int i = 0; i < 4; ++i) v.rgba[i] = rgba[static_cast<std::size_t>(i)];
  switch (s.kind) {
    case Shape::Kind::kBox:
      v.shape = WorldVisual::Shape::kBox;
      v.size = s.half;
      break;
    case Shape::Kind::kPlane:
      v.shape = WorldVisual::Shape::kBox;  // a wide thin slab under the point
      v.size = Vec3(0.6, 0.8, 0.001);
      break;
    case Shape::Kind::kSphere:
      v.shape = WorldVisual::Shape::kSphere;
      v.size = Vec3(s.radius, 0, 0);
      break;
    case Shape::Kind::kCylinder:
    case Shape::Kind::kCapsule:
      v.shape = s.kind == Shape::Kind::kCylinder ? WorldVisual::Shape::kCylinder
                                                 : WorldVisual::Shape::kCapsule;
      v.size = Vec3(s.radius, s.half_length, 0);
      v.axis = s.axis;
      break;
    case Shape::Kind::kPatch:
      v.shape = WorldVisual::Shape::kPatch;
      v.size = Vec3(s.half.x(), s.half.y(), 0.005);
      break;
  }
  return v;
}

std::string Rgba(const std::array<float, 4>& c) {
  std::ostringstream s;
  s << c[0] << " " << c[1] << " " << c[2] << " " << c[3];
  return s.str();
}

// A shape as an MJCF geom.
std::string Geom(const Shape& s, const std::string& name, const std::array<float, 4>& rgba,
                 const char* contact) {
  std::ostringstream g;
  g.precision(10);
  g << "<geom name=\"" << name << "\" ";
  switch (s.kind) {
    case Shape::Kind::kBox:
    case Shape::Kind::kPatch:
      g << "type=\"box\" pos=\"" << s.center.x() << " " << s.center.y() << " " << s.center.z()
        << "\" size=\"" << s.half.x() << " " << s.half.y() << " " << std::max(1e-3, s.half.z())
        << "\" ";
      break;
    case Shape::Kind::kPlane: {
      const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), s.axis);
      g << "type=\"plane\" pos=\"" << s.center.x() << " " << s.center.y() << " " << s.center.z()
        << "\" quat=\"" << q.w() << " " << q.x() << " " << q.y() << " " << q.z()
        << "\" size=\"1.5 1.5 0.01\" ";
      break;
    }
    case Shape::Kind::kSphere:
      g << "type=\"sphere\" pos=\"" << s.center.x() << " " << s.center.y() << " " << s.center.z()
        << "\" size=\"" << s.radius << "\" ";
      break;
    case Shape::Kind::kCylinder:
    case Shape::Kind::kCapsule: {
      const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), s.axis);
      g << "type=\"" << (s.kind == Shape::Kind::kCylinder ? "cylinder" : "capsule") << "\" pos=\""
        << s.center.x() << " " << s.center.y() << " " << s.center.z() << "\" quat=\"" << q.w()
        << " " << q.x() << " " << q.y() << " " << q.z() << "\" size=\"" << s.radius << " "
        << s.half_length << "\" ";
      break;
    }
  }
  g << "rgba=\"" << Rgba(rgba) << "\" " << contact << "/>\n";
  return g.str();
}

constexpr int kMaxStains = Scene::kMaxStains;
constexpr int kMaxPushes = 256;
constexpr int kMaxPending = 64;  // latency delay line per observation

class SceneWorld final : public World {
 public:
  explicit SceneWorld(const Scene& scene) : scene_(scene) {
    const Scene& s = scene_;
    // Contact bodies, in order: the plant's surface indices.
    for (std::size_t b = 0; b < s.bodies.size(); ++b) {
      if (s.bodies[b].contact) contact_of_surface_.push_back(static_cast<int>(b));
    }
    body_shape_.resize(s.bodies.size());
    body_moves_.resize(s.bodies.size());
    for (std::size_t b = 0; b < s.bodies.size(); ++b) body_shape_[b] = s.bodies[b].shape;
    // Coverage maps of the wipeable bodies (boxes and patches: their top faces).
    maps_.resize(s.bodies.size());
    for (std::size_t b = 0; b < s.bodies.size(); ++b) {
      const Body& body = s.bodies[b];
      if (!body.wipeable) continue;
      Map& m = maps_[b];
      m.cell = body.wipeable->cell;
      m.x0 = body.shape.center.x() - body.shape.half.x();
      m.y0 = body.shape.center.y() - body.shape.half.y();
      m.nx = std::max(1, static_cast<int>(std::lround(2 * body.shape.half.x() / m.cell)));
      m.ny = std::max(1, static_cast<int>(std::lround(2 * body.shape.half.y() / m.cell)));
      m.dirty.assign(static_cast<std::size_t>(m.nx) * static_cast<std::size_t>(m.ny), 0);
    }
    stains_.reserve(kMaxStains);
    pushes_.reserve(kMaxPushes);
    holdables_.resize(s.holdables.size());
    for (std::size_t h = 0; h < s.holdables.size(); ++h) {
      holdables_[h].held = s.holdables[h].held;
      holdables_[h].position = s.holdables[h].position;
    }
    timers_.resize(s.timers.size());
    for (std::size_t i = 0; i < s.timers.size(); ++i) timers_[i].running = s.timers[i].running;
    flags_.resize(s.flags.size());
    for (std::size_t i = 0; i < s.flags.size(); ++i) flags_[i] = s.flags[i].value;
    choice_.resize(s.choices.size());
    for (std::size_t i = 0; i < s.choices.size(); ++i) {
      const auto& c = s.choices[i];
      const auto it = std::find(c.options.begin(), c.options.end(), c.initial);
      choice_[i] = it == c.options.end() ? 0 : static_cast<int>(it - c.options.begin());
    }
    people_.resize(s.people.size());
    for (std::size_t p = 0; p < s.people.size(); ++p) {
      people_[p].present = s.people[p].present;
      for (const Body& b : s.people[p].bodies) {
        people_[p].shape.push_back(b.shape);
        people_[p].moves.emplace_back();
      }
    }
    // Obstacles: bodies with a margin, then people's bodies with one.
    for (std::size_t b = 0; b < s.bodies.size(); ++b) {
      if (!s.bodies[b].obstacle) continue;
      obstacles_.push_back({static_cast<int>(b), -1, -1});
    }
    for (std::size_t p = 0; p < s.people.size(); ++p) {
      for (std::size_t k = 0; k < s.people[p].bodies.size(); ++k) {
        if (s.people[p].bodies[k].obstacle) {
          obstacles_.push_back({-1, static_cast<int>(p), static_cast<int>(k)});
        }
      }
    }
    // Observations, resolved to indices once.
    for (const Observation& o : s.observations) {
      Resolved r;
      r.kind = o.kind;
      r.within = o.within;
      r.leave = std::max(o.within, o.leave);
      r.debounce = o.debounce;
      r.min = o.min;
      r.max = o.max;
      r.latency = o.latency;
      switch (o.kind) {
        case Observation::Kind::kNear:
          r.index = s.TargetIndex(o.of);
          break;
        case Observation::Kind::kHolding:
          r.index = s.HoldableIndex(o.of);
          break;
        case Observation::Kind::kDirty:
          r.index = s.BodyIndex(o.of);
          break;
        case Observation::Kind::kTimer:
        case Observation::Kind::kExpired:
          r.index = s.TimerIndex(o.of);
          break;
        case Observation::Kind::kFlag:
          r.index = s.FlagIndex(o.of);
          break;
        case Observation::Kind::kChoice: {
          r.index = s.ChoiceIndex(o.of);
          if (r.index >= 0) {
            const auto& opts = s.choices[static_cast<std::size_t>(r.index)].options;
            r.option =
                static_cast<int>(std::find(opts.begin(), opts.end(), o.option) - opts.begin());
          }
          break;
        }
        case Observation::Kind::kPresent:
          r.index = s.PersonIndex(o.of);
          break;
        case Observation::Kind::kInside: {
          r.index = s.PersonIndex(o.of);
          if (r.index >= 0)
            r.option = IndexByName(s.people[static_cast<std::size_t>(r.index)].bodies, o.body);
          break;
        }
      }
      if (r.index < 0 || (o.kind == Observation::Kind::kChoice && r.option < 0) ||
          (o.kind == Observation::Kind::kInside && r.option < 0)) {
        throw std::invalid_argument("SceneWorld: observation '" + o.name + "' refers to '" + o.of +
                                    "', which the scene does not have");
      }
      r.pending.reserve(kMaxPending);
      observations_.push_back(std::move(r));
    }
    for (const sim::Target& t : s.targets) {
      bool ok = true;
      switch (t.kind) {
        case sim::Target::Kind::kPoint:
          break;
        case sim::Target::Kind::kStain:
          ok = s.BodyIndex(t.of) >= 0 &&
               s.bodies[static_cast<std::size_t>(s.BodyIndex(t.of))].wipeable;
          break;
        case sim::Target::Kind::kHoldable:
          ok = s.HoldableIndex(t.of) >= 0;
          break;
        case sim::Target::Kind::kPersonBody:
          ok = s.PersonIndex(t.of) >= 0 &&
               IndexByName(s.people[static_cast<std::size_t>(s.PersonIndex(t.of))].bodies,
                           t.body) >= 0;
          break;
      }
      if (!ok)
        throw std::invalid_argument("SceneWorld: target '" + t.name + "' refers to '" + t.of +
                                    "', which the scene does not have");
    }
    // The reported values at the start.
    for (std::size_t i = 0; i < observations_.size(); ++i) {
      Resolved& r = observations_[i];
      r.value = r.raw = r.steady = r.sent = Raw(static_cast<int>(i), false);
    }
  }

  const char* name() const noexcept override { return scene_.name.c_str(); }
  const Scene& scene() const noexcept override { return scene_; }

  std::vector<std::string> observation_names() const override {
    std::vector<std::string> out;
    for (const Observation& o : scene_.observations) out.push_back(o.name);
    return out;
  }
  std::vector<std::string> target_names() const override {
    std::vector<std::string> out;
    for (const sim::Target& t : scene_.targets) out.push_back(t.name);
    return out;
  }

  // Live (with its hysteresis), unless the observation lags or is debounced: then what
  // Update last reported.
  bool Observe(int index) const noexcept override {
    if (index < 0 || static_cast<std::size_t>(index) >= observations_.size()) return false;
    const Resolved& r = observations_[static_cast<std::size_t>(index)];
    return r.latency > 0 || r.debounce > 0 ? r.value : Raw(index, r.raw);
  }

  bool Target(std::string_view name, Vec3& p) const noexcept override {
    for (std::size_t i = 0; i < scene_.targets.size(); ++i) {
      if (scene_.targets[i].name == name) return TargetAt(static_cast<int>(i), p);
    }
    return false;
  }

  std::vector<Surface> Surfaces() const override {
    std::vector<Surface> out;
    for (const int b : contact_of_surface_) {
      const Shape shape = scene_.bodies[static_cast<std::size_t>(b)].shape;
      Surface s;
      s.distance = [shape](const Vec3& x) { return SignedDistance(shape, x); };
      s.normal = [shape](const Vec3& x) { return OutwardNormal(shape, x); };
      out.push_back(std::move(s));
    }
    return out;
  }

  std::vector<Obstacle> Obstacles() const override {
    std::vector<Obstacle> out;
    for (std::size_t i = 0; i < obstacles_.size(); ++i) {
      const ObstacleRef& o = obstacles_[i];
      Obstacle ob;
      if (o.body >= 0) {
        const Body& b = scene_.bodies[static_cast<std::size_t>(o.body)];
        ob.name = b.name;
        ob.margin = *b.obstacle;
        ob.moves = true;  // bodies move with `move` events
      } else {
        const Person& p = scene_.people[static_cast<std::size_t>(o.person)];
        const Body& b = p.bodies[static_cast<std::size_t>(o.part)];
        ob.name = p.name + "/" + b.name;
        ob.margin = *b.obstacle;
        ob.person = true;
        ob.moves = true;
      }
      ob.shape = ObstacleShape(static_cast<int>(i));
      out.push_back(std::move(ob));
    }
    return out;
  }

  // An absent person's body is moved far away (no barrier is active there).
  Shape ObstacleShape(int index) const noexcept override {
    const ObstacleRef& o = obstacles_[static_cast<std::size_t>(index)];
    if (o.body >= 0) return body_shape_[static_cast<std::size_t>(o.body)];
    const PersonState& p = people_[static_cast<std::size_t>(o.person)];
    Shape s = p.shape[static_cast<std::size_t>(o.part)];
    if (!p.present) s.center = Vec3(0, 0, kAway);
    return s;
  }

  bool Accepts(const WorldEvent& e, std::string& why) const override {
    const Scene& s = scene_;
    switch (e.kind) {
      case WorldEvent::Kind::kChoose: {
        const int c = s.ChoiceIndex(e.name);
        if (c < 0) {
          why = "no choice '" + e.name + "' in the scene";
          return false;
        }
        const auto& opts = s.choices[static_cast<std::size_t>(c)].options;
        if (std::find(opts.begin(), opts.end(), e.value) != opts.end()) return true;
        why = "choice '" + e.name + "' is one of " + Join(opts);
        return false;
      }
      case WorldEvent::Kind::kSet:
        if (s.FlagIndex(e.name) >= 0) return true;
        why = "no flag '" + e.name + "' in the scene";
        return false;
      case WorldEvent::Kind::kStain: {
        const int b = s.BodyIndex(e.name);
        if (b < 0 || !s.bodies[static_cast<std::size_t>(b)].wipeable) {
          why = "no wipeable body '" + e.name + "' in the scene";
          return false;
        }
        const Shape& sh = s.bodies[static_cast<std::size_t>(b)].shape;
        if (e.radius > 0 && std::abs(e.position.x() - sh.center.x()) + e.radius <= sh.half.x() &&
            std::abs(e.position.y() - sh.center.y()) + e.radius <= sh.half.y())
          return true;
        char text[160];
        std::snprintf(text, sizeof text,
                      "a stain must lie on the %s (x %.2f..%.2f m, y %.2f..%.2f m)", e.name.c_str(),
                      sh.center.x() - sh.half.x(), sh.center.x() + sh.half.x(),
                      sh.center.y() - sh.half.y(), sh.center.y() + sh.half.y());
        why = text;
        return false;
      }
      case WorldEvent::Kind::kDrop:
        if (s.HoldableIndex(e.name) >= 0) return true;
        why = "nothing called '" + e.name + "' is held in the scene";
        return false;
      case WorldEvent::Kind::kPush:
        return true;
      case WorldEvent::Kind::kMove: {
        int p = -1, part = -1;
        const int found = ResolveMovable(e.name, p, part);
        if (found >= 0 || found == -2) return true;
        why = "nothing called '" + e.name + "' can be moved (a body, or PERSON/BODY)";
        return false;
      }
      case WorldEvent::Kind::kDry:
        if (s.TimerIndex(e.name) >= 0) return true;
        why = "no timer '" + e.name + "' in the scene";
        return false;
      case WorldEvent::Kind::kEnter:
      case WorldEvent::Kind::kLeave:
        if (s.PersonIndex(e.name) >= 0) return true;
        why = "no person '" + e.name + "' in the scene";
        return false;
    }
    why = "unknown event";
    return false;
  }

  const char* Apply(const WorldEvent& e) noexcept override {
    const Scene& s = scene_;
    switch (e.kind) {
      case WorldEvent::Kind::kChoose: {
        const int c = s.ChoiceIndex(e.name);
        if (c < 0) return "no such choice";
        const auto& opts = s.choices[static_cast<std::size_t>(c)].options;
        const auto it = std::find(opts.begin(), opts.end(), e.value);
        if (it == opts.end()) return "no such option";
        const int option = static_cast<int>(it - opts.begin());
        int& now = choice_[static_cast<std::size_t>(c)];
        if (now == option) return "already the choice";
        now = option;
        return nullptr;
      }
      case WorldEvent::Kind::kSet: {
        const int f = s.FlagIndex(e.name);
        if (f < 0) return "no such flag";
        auto&& flag = flags_[static_cast<std::size_t>(f)];
        if (static_cast<bool>(flag) == e.flag) return e.flag ? "already set" : "already clear";
        flag = e.flag;
        return nullptr;
      }
      case WorldEvent::Kind::kStain:
        return AddStain(e);
      case WorldEvent::Kind::kDrop: {
        const int h = s.HoldableIndex(e.name);
        if (h < 0) return "no such holdable";
        if (!holdables_[static_cast<std::size_t>(h)].held) return "it is not held";
        Drop(static_cast<std::size_t>(h), Vec3::Zero());
        return nullptr;
      }
      case WorldEvent::Kind::kPush:
        if (pushes_.size() >= pushes_.capacity()) return "too many pushes in one run";
        pushes_.push_back({e.t, e.t + e.duration, e.force});
        return nullptr;
      case WorldEvent::Kind::kMove: {
        int p = -1, part = -1;
        const int b = ResolveMovable(e.name, p, part);
        Move m{e.t, e.t + std::max(0.0, e.duration), Vec3::Zero(), e.position, true};
        if (b >= 0) {
          m.from = body_shape_[static_cast<std::size_t>(b)].center;
          body_moves_[static_cast<std::size_t>(b)] = m;
        } else if (p >= 0 && part >= 0) {
          PersonState& ps = people_[static_cast<std::size_t>(p)];
          m.from = ps.shape[static_cast<std::size_t>(part)].center;
          ps.moves[static_cast<std::size_t>(part)] = m;
        } else {
          return "nothing of that name moves";
        }
        return nullptr;
      }
      case WorldEvent::Kind::kDry: {
        const int i = s.TimerIndex(e.name);
        if (i < 0) return "no such timer";
        if (!timers_[static_cast<std::size_t>(i)].running) return "the timer is not running";
        timers_[static_cast<std::size_t>(i)].running = false;
        return nullptr;
      }
      case WorldEvent::Kind::kEnter:
      case WorldEvent::Kind::kLeave: {
        const int p = s.PersonIndex(e.name);
        if (p < 0) return "no such person";
        PersonState& ps = people_[static_cast<std::size_t>(p)];
        const bool enter = e.kind == WorldEvent::Kind::kEnter;
        // An entry while present is no new visit, and does not undo one being served
        // (they leave as they were going to); a person who leaves unserved stays
        // unserved on that visit.
        if (enter == ps.present)
          return enter ? "the person is already present" : "the person is not present";
        if (enter) ++ps.visits;
        ps.present = enter;
        ps.leaving = -1;
        return nullptr;
      }
    }
    return "unknown event";
  }

  void Update(const PlantState& st, double t, double dt) noexcept override {
    t_ = t;
    x_ = st.x;
    const int touched = st.contact_surface >= 0 && static_cast<std::size_t>(st.contact_surface) <
                                                       contact_of_surface_.size()
                            ? contact_of_surface_[static_cast<std::size_t>(st.contact_surface)]
                            : -1;
    const double force = st.contact_force.norm();
    if (touched >= 0 && force > 1.0) stats_.contact_time += dt;
    // Moving bodies.
    for (std::size_t b = 0; b < body_moves_.size(); ++b) Advance(body_moves_[b], body_shape_[b], t);
    for (PersonState& p : people_) {
      for (std::size_t k = 0; k < p.moves.size(); ++k) Advance(p.moves[k], p.shape[k], t);
    }
    // Holdables: held ones follow the tool; a push over the threshold knocks them
    // out (on its rising edge); the gripper closes after a completed reach.
    const Vec3 push = PushForce(t);
    for (std::size_t h = 0; h < holdables_.size(); ++h) {
      HoldableState& hs = holdables_[h];
      const Holdable& spec = scene_.holdables[h];
      if (hs.held) hs.position = st.x;
      const bool hard = push.norm() > spec.drop_force;
      if (hs.held && hard && !hs.was_hard) Drop(h, push);
      hs.was_hard = hard;
      if (hs.closing >= 0 && t >= hs.closing) {
        hs.closing = -1;
        hs.held = true;
        ++hs.pickups;
      }
    }
    // Timers and people.
    for (std::size_t i = 0; i < timers_.size(); ++i) {
      if (timers_[i].running && t - timers_[i].started >= scene_.timers[i].duration)
        timers_[i].running = false;
    }
    for (PersonState& p : people_) {
      if (p.leaving >= 0 && t >= p.leaving) {
        p.leaving = -1;
        p.present = false;
        ++p.served;
      }
    }
    // Sweep the cells under the pad of the wipeable body touched.
    if (touched >= 0 && maps_[static_cast<std::size_t>(touched)].nx > 0) {
      const Wipeable& w = *scene_.bodies[static_cast<std::size_t>(touched)].wipeable;
      if (force > w.contact_force) Sweep(touched, st.x, w, t);
    }
    // Observations: the underlying value with its hysteresis, held until a change lasted
    // the debounce time, then reported after the latency.
    for (std::size_t i = 0; i < observations_.size(); ++i) {
      Resolved& r = observations_[i];
      const bool now = Raw(static_cast<int>(i), r.raw);
      if (now != r.raw) {
        r.raw = now;
        r.raw_since = t;
      }
      if (r.raw != r.steady && t - r.raw_since >= r.debounce - 1e-12) r.steady = r.raw;
      if (r.latency <= 0) {
        r.value = r.steady;
        continue;
      }
      if (r.steady != r.sent && r.pending.size() < r.pending.capacity()) {
        r.pending.push_back({t + r.latency, r.steady});
        r.sent = r.steady;
      }
      std::size_t done = 0;
      while (done < r.pending.size() && r.pending[done].first <= t + 1e-12)
        r.value = r.pending[done++].second;
      if (done > 0)
        r.pending.erase(r.pending.begin(), r.pending.begin() + static_cast<std::ptrdiff_t>(done));
    }
  }

  void OnReached(std::string_view target, double t) noexcept override {
    const Scene& s = scene_;
    for (std::size_t h = 0; h < s.holdables.size(); ++h) {
      HoldableState& hs = holdables_[h];
      if (s.holdables[h].picked_by == target && !hs.held && hs.closing < 0)
        hs.closing = t + s.holdables[h].pickup_delay;
    }
    for (std::size_t i = 0; i < s.timers.size(); ++i) {
      if (s.timers[i].started_by == target) {
        timers_[i].running = true;
        timers_[i].started = t;
        ++timers_[i].starts;
      }
    }
    for (std::size_t i = 0; i < s.flags.size(); ++i) {
      if (s.flags[i].set_by == target) flags_[i] = true;
      if (s.flags[i].cleared_by == target) flags_[i] = false;
    }
    Serve(target, t);
  }

  void OnStillAt(std::string_view target, double t) noexcept override { Serve(target, t); }

  // The people `target` serves who are present and not yet served: they leave after
  // their time; what is handed to them leaves the gripper, and a new one waits at its
  // restock.
  void Serve(std::string_view target, double t) noexcept {
    const Scene& s = scene_;
    for (std::size_t p = 0; p < s.people.size(); ++p) {
      PersonState& ps = people_[p];
      if (s.people[p].served_by != target || !ps.present || ps.leaving >= 0) continue;
      ps.leaving = t + s.people[p].leaves_after;
      for (std::size_t h = 0; h < s.holdables.size(); ++h) {
        HoldableState& hs = holdables_[h];
        if (s.holdables[h].handed_to != s.people[p].name || !hs.held) continue;
        hs.held = false;
        hs.closing = -1;
        ++hs.handed;
        hs.position = s.holdables[h].restock.value_or(Vec3(0.0, 0.0, kAway));
      }
    }
  }

  Vec3 PushForce(double t) const noexcept override {
    Vec3 f = Vec3::Zero();
    for (const Push& p : pushes_) {
      if (t >= p.start && t < p.end) f += p.force;
    }
    return f;
  }

  const WorldStats& stats() const noexcept override { return stats_; }

  std::vector<WorldGoal> Goals() const override {
    std::vector<WorldGoal> out;
    const Scene& s = scene_;
    for (std::size_t b = 0; b < s.bodies.size(); ++b) {
      if (!s.bodies[b].wipeable) continue;
      WorldGoal g{"stains removed on " + s.bodies[b].name, 0, 0};
      for (const Stain& st : stains_) {
        if (st.body != static_cast<int>(b)) continue;
        ++g.total;
        g.achieved += st.removed >= 0;
      }
      out.push_back(g);
    }
    for (std::size_t h = 0; h < s.holdables.size(); ++h) {
      const HoldableState& hs = holdables_[h];
      const bool restocks = !s.holdables[h].handed_to.empty() && s.holdables[h].restock;
      out.push_back(
          {s.holdables[h].name + (restocks ? " picked up after each drop and each handover"
                                           : " picked up after each drop"),
           hs.pickups, hs.drops + (restocks ? hs.handed : 0)});
    }
    for (std::size_t p = 0; p < s.people.size(); ++p) {
      if (s.people[p].served_by.empty()) continue;
      out.push_back(
          {s.people[p].name + " served on each visit", people_[p].served, people_[p].visits});
    }
    return out;
  }

  double DistanceToPeople(const Vec3& x) const noexcept override {
    double best = std::numeric_limits<double>::infinity();
    for (const PersonState& p : people_) {
      if (!p.present) continue;
      for (const Shape& s : p.shape) best = std::min(best, SolidDistance(s, x));
    }
    return best;
  }

  int Visuals(WorldVisual* out, int capacity) const noexcept override {
    int n = 0;
    auto add = [&](const WorldVisual& v) {
      if (n < capacity) out[n++] = v;
    };
    const Scene& s = scene_;
    for (std::size_t b = 0; b < s.bodies.size(); ++b) {
      add(VisualOf(body_shape_[b], b, s.bodies[b].rgba, WorldVisual::Role::kBody));
    }
    for (const Stain& st : stains_) {
      if (st.removed >= 0) continue;
      const double left = st.cells > 0 ? static_cast<double>(st.dirty) / st.cells : 0;
      WorldVisual v;
      v.shape = WorldVisual::Shape::kDisc;
      v.role = WorldVisual::Role::kStain;
      v.index = static_cast<std::uint16_t>(st.body);
      v.position = Vec3(st.centre.x(), st.centre.y(),
                        TopOf(body_shape_[static_cast<std::size_t>(st.body)]) + 0.001);
      v.size = Vec3(st.radius, 0, 0);
      v.rgba[0] = 0.55f;
      v.rgba[1] = 0.35f;
      v.rgba[2] = 0.15f;
      v.rgba[3] = static_cast<float>(0.3 + 0.7 * left);
      add(v);
    }
    for (std::size_t h = 0; h < s.holdables.size(); ++h) {
      if (holdables_[h].position.z() > kAway / 2) continue;  // handed away
      Shape box;
      box.kind = Shape::Kind::kBox;
      box.center = holdables_[h].position;
      box.half = s.holdables[h].half;
      WorldVisual v = VisualOf(box, h, s.holdables[h].rgba, WorldVisual::Role::kHoldable);
      v.held = holdables_[h].held;
      add(v);
    }
    for (std::size_t p = 0; p < s.people.size(); ++p) {
      if (!people_[p].present) continue;
      for (std::size_t k = 0; k < s.people[p].bodies.size(); ++k) {
        add(VisualOf(people_[p].shape[k], p, s.people[p].bodies[k].rgba,
                     WorldVisual::Role::kPerson));
      }
    }
    return n;
  }

  std::string MjcfGeoms() const override {
    const char* contact =
        "contype=\"1\" conaffinity=\"1\" friction=\"0.3 0.005 0.0001\" solimp=\"0.01 0.95 0.001\"";
    std::string out;
    int surface = 0;
    for (const Body& b : scene_.bodies) {
      const Shape& shape = b.mujoco_shape ? *b.mujoco_shape : b.shape;
      if (b.contact) {
        out += Geom(shape, "surface" + std::to_string(surface++), b.rgba, contact);
      } else if (!(shape.kind == Shape::Kind::kPatch && !b.mujoco_shape)) {
        out += Geom(shape, "body_" + b.name, b.rgba, "contype=\"0\" conaffinity=\"0\"");
      }
    }
    return out;
  }

 private:
  struct Map {
    double cell = 0.005, x0 = 0, y0 = 0;
    int nx = 0, ny = 0;
    std::vector<std::uint8_t> dirty;
  };
  struct Stain {
    int body = 0;
    Vec3 centre = Vec3::Zero();
    double radius = 0, appeared = 0, removed = -1;
    int cells = 0, dirty = 0;
  };
  struct Push {
    double start, end;
    Vec3 force;
  };
  struct HoldableState {
    bool held = true, was_hard = false;
    double closing = -1;
    Vec3 position = Vec3::Zero();
    int drops = 0, pickups = 0, handed = 0;
  };
  struct TimerState {
    bool running = false;
    double started = 0;
    int starts = 0;
  };
  struct Move {
    double t0 = 0, t1 = 0;
    Vec3 from = Vec3::Zero(), to = Vec3::Zero();
    bool active = false;
  };
  struct PersonState {
    bool present = false;
    double leaving = -1;
    int visits = 0, served = 0;
    std::vector<Shape> shape;
    std::vector<Move> moves;
  };
  struct ObstacleRef {
    int body, person, part;
  };
  struct Resolved {
    Observation::Kind kind = Observation::Kind::kFlag;
    int index = -1, option = -1;
    double within = 0, leave = 0, latency = 0, debounce = 0;
    Vec3 min, max;
    bool value = false;    // reported
    bool raw = false;      // underlying, with its hysteresis
    double raw_since = 0;  // when raw took its value
    bool steady = false;   // raw once it lasted `debounce`
    bool sent = false;     // the last steady value put into the latency's pipeline
    std::vector<std::pair<double, bool>> pending;  // (when, value) not yet reported
  };

  static std::string Join(const std::vector<std::string>& v) {
    std::string s;
    for (std::size_t i = 0; i < v.size(); ++i)
      s += (i ? (i + 1 == v.size() ? " or " : ", ") : "") + v[i];
    return s;
  }

  static void Advance(Move& m, Shape& shape, double t) noexcept {
    if (!m.active || t < m.t0) return;
    const double w = m.t1 > m.t0 ? std::min(1.0, (t - m.t0) / (m.t1 - m.t0)) : 1.0;
    shape.center = m.from + w * (m.to - m.from);
    if (w >= 1.0) m.active = false;
  }

  // A body's index, or -2 with (person, part) for "person/body"; -3 if neither.
  int ResolveMovable(const std::string& name, int& person, int& part) const noexcept {
    person = part = -1;
    const int b = scene_.BodyIndex(name);
    if (b >= 0) return b;
    const std::size_t slash = name.find('/');
    const std::string who = slash == std::string::npos ? name : name.substr(0, slash);
    const int p = scene_.PersonIndex(who);
    if (p < 0) return -3;
    const auto& bodies = scene_.people[static_cast<std::size_t>(p)].bodies;
    if (slash == std::string::npos) {
      if (bodies.size() != 1) return -3;
      part = 0;
    } else {
      part = IndexByName(bodies, name.substr(slash + 1));
      if (part < 0) return -3;
    }
    person = p;
    return -2;
  }

  // The stain the camera reports on body b: appeared at least a latency ago, and its
  // removal not yet seen.
  int SeenStain(int b) const noexcept {
    const double latency = scene_.bodies[static_cast<std::size_t>(b)].wipeable->latency;
    for (std::size_t i = 0; i < stains_.size(); ++i) {
      const Stain& s = stains_[i];
      if (s.body == b && t_ - s.appeared >= latency && (s.removed < 0 || t_ - s.removed < latency))
        return static_cast<int>(i);
    }
    return -1;
  }
  int LatestStain(int b) const noexcept {
    for (std::size_t i = stains_.size(); i-- > 0;) {
      if (stains_[i].body == b && stains_[i].removed < 0) return static_cast<int>(i);
    }
    return -1;
  }

  bool TargetAt(int index, Vec3& p) const noexcept {
    const sim::Target& t = scene_.targets[static_cast<std::size_t>(index)];
    switch (t.kind) {
      case sim::Target::Kind::kPoint:
        p = t.point;
        break;
      case sim::Target::Kind::kStain: {
        const int b = scene_.BodyIndex(t.of);
        int s = SeenStain(b);
        if (s < 0) s = LatestStain(b);
        if (s < 0) return false;
        p = stains_[static_cast<std::size_t>(s)].centre;
        p.z() = TopOf(body_shape_[static_cast<std::size_t>(b)]);
        break;
      }
      case sim::Target::Kind::kHoldable:
        p = holdables_[static_cast<std::size_t>(scene_.HoldableIndex(t.of))].position;
        break;
      case sim::Target::Kind::kPersonBody: {
        const int who = scene_.PersonIndex(t.of);
        const int part = IndexByName(scene_.people[static_cast<std::size_t>(who)].bodies, t.body);
        p = people_[static_cast<std::size_t>(who)].shape[static_cast<std::size_t>(part)].center;
        break;
      }
    }
    p += t.offset;
    return true;
  }

  // The underlying value of observation i now; `was` its last value (a near observation
  // that holds turns off only beyond `leave`).
  bool Raw(int i, bool was) const noexcept {
    const Resolved& r = observations_[static_cast<std::size_t>(i)];
    const auto k = static_cast<std::size_t>(r.index);
    switch (r.kind) {
      case Observation::Kind::kNear: {
        Vec3 p;
        return TargetAt(r.index, p) && (x_ - p).norm() <= (was ? r.leave : r.within);
      }
      case Observation::Kind::kHolding:
        return holdables_[k].held;
      case Observation::Kind::kDirty:
        return SeenStain(r.index) >= 0;
      case Observation::Kind::kTimer:
        return timers_[k].running;
      case Observation::Kind::kExpired:
        return !timers_[k].running;
      case Observation::Kind::kFlag:
        return flags_[k];
      case Observation::Kind::kChoice:
        return choice_[k] == r.option;
      case Observation::Kind::kPresent:
        return people_[k].present;
      case Observation::Kind::kInside: {
        if (!people_[k].present) return false;
        const Vec3& c = people_[k].shape[static_cast<std::size_t>(r.option)].center;
        return (c.array() >= r.min.array()).all() && (c.array() <= r.max.array()).all();
      }
    }
    return false;
  }

  const char* AddStain(const WorldEvent& e) noexcept {
    const int b = scene_.BodyIndex(e.name);
    if (b < 0) return "no such body";
    if (stains_.size() >= stains_.capacity()) return "too many stains in one run";
    Map& m = maps_[static_cast<std::size_t>(b)];
    if (m.nx == 0) return "the body is not wipeable";
    Stain st;
    st.body = b;
    st.centre = e.position;
    st.radius = e.radius;
    st.appeared = e.t;
    for (int i = 0; i < m.nx; ++i) {
      for (int j = 0; j < m.ny; ++j) {
        const double cx = m.x0 + (i + 0.5) * m.cell, cy = m.y0 + (j + 0.5) * m.cell;
        if (std::hypot(cx - e.position.x(), cy - e.position.y()) <= e.radius) {
          m.dirty[static_cast<std::size_t>(i * m.ny + j)] = 1;
          ++st.cells;
        }
      }
    }
    st.dirty = st.cells;
    stains_.push_back(st);
    return nullptr;
  }

  void Sweep(int b, const Vec3& x, const Wipeable& w, double t) noexcept {
    Map& m = maps_[static_cast<std::size_t>(b)];
    const int r = static_cast<int>(std::ceil(w.pad_radius / m.cell));
    const int ci = static_cast<int>((x.x() - m.x0) / m.cell),
              cj = static_cast<int>((x.y() - m.y0) / m.cell);
    const double pad2 = w.pad_radius * w.pad_radius;
    for (int i = std::max(0, ci - r); i <= std::min(m.nx - 1, ci + r); ++i) {
      for (int j = std::max(0, cj - r); j <= std::min(m.ny - 1, cj + r); ++j) {
        std::uint8_t& cell = m.dirty[static_cast<std::size_t>(i * m.ny + j)];
        if (cell == 0) continue;
        const double cx = m.x0 + (i + 0.5) * m.cell, cy = m.y0 + (j + 0.5) * m.cell;
        const double dx = cx - x.x(), dy = cy - x.y();
        if (dx * dx + dy * dy > pad2) continue;
        cell = 0;
        for (Stain& st : stains_) {
          const double ex = cx - st.centre.x(), ey = cy - st.centre.y();
          if (st.body == b && st.removed < 0 && ex * ex + ey * ey <= st.radius * st.radius) {
            if (--st.dirty < w.remove_below * st.cells) st.removed = t;
          }
        }
      }
    }
  }

  // Knocked out of the gripper: it lands `throw_distance` along the push (straight
  // down without one), on the top of the body it falls onto, 2 cm inside its edge.
  void Drop(std::size_t h, const Vec3& push) noexcept {
    HoldableState& hs = holdables_[h];
    if (!hs.held) return;
    const Holdable& spec = scene_.holdables[h];
    hs.held = false;
    hs.closing = -1;
    ++hs.drops;
    Vec3 at = x_;
    const Vec3 flat(push.x(), push.y(), 0.0);
    if (flat.norm() > 1e-9) at += spec.throw_distance * flat.normalized();
    const int b = scene_.BodyIndex(spec.lands_on);
    if (b >= 0) {
      const Shape& s = body_shape_[static_cast<std::size_t>(b)];
      const double hx = std::max(0.0, s.half.x() - 0.02), hy = std::max(0.0, s.half.y() - 0.02);
      at.x() = std::clamp(at.x(), s.center.x() - hx, s.center.x() + hx);
      at.y() = std::clamp(at.y(), s.center.y() - hy, s.center.y() + hy);
      at.z() = TopOf(s);
    }
    hs.position = at;
  }

  Scene scene_;
  std::vector<int> contact_of_surface_;
  std::vector<Shape> body_shape_;
  std::vector<Move> body_moves_;
  std::vector<Map> maps_;
  std::vector<Stain> stains_;
  std::vector<Push> pushes_;
  std::vector<HoldableState> holdables_;
  std::vector<TimerState> timers_;
  std::vector<bool> flags_;
  std::vector<int> choice_;
  std::vector<PersonState> people_;
  std::vector<ObstacleRef> obstacles_;
  std::vector<Resolved> observations_;
  WorldStats stats_;
  double t_ = 0.0;
  Vec3 x_ = Vec3::Zero();
};

}  // namespace

std::unique_ptr<World> MakeSceneWorld(const Scene& scene) {
  return std::make_unique<SceneWorld>(scene);
}

const std::string& VisualName(const Scene& scene, const WorldVisual& v) noexcept {
  static const std::string kNone;
  const std::size_t i = v.index;
  switch (v.role) {
    case WorldVisual::Role::kBody:
    case WorldVisual::Role::kStain:
      return i < scene.bodies.size() ? scene.bodies[i].name : kNone;
    case WorldVisual::Role::kHoldable:
      return i < scene.holdables.size() ? scene.holdables[i].name : kNone;
    case WorldVisual::Role::kPerson:
      return i < scene.people.size() ? scene.people[i].name : kNone;
  }
  return kNone;
}

}  // namespace rtlplan::sim
