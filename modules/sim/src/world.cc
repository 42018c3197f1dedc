#include "rtlplan/sim/world.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>

namespace rtlplan::sim {

namespace {

WorldVisual Visual(WorldVisual::Shape shape, const char* name, const Vec3& at, const Vec3& size,
                   float r, float g, float b, float a = 1.0f) {
  WorldVisual v;
  v.shape = shape;
  std::snprintf(v.name, sizeof(v.name), "%s", name);
  v.position = at;
  v.size = size;
  v.rgba[0] = r;
  v.rgba[1] = g;
  v.rgba[2] = b;
  v.rgba[3] = a;
  return v;
}

struct Push {
  double start, end;
  Vec3 force;
};

// Pushes shared by both worlds (capacity reserved: Apply stays allocation-free).
class Pushes {
 public:
  Pushes() { pushes_.reserve(256); }
  void Add(const WorldEvent& e) {
    if (pushes_.size() < pushes_.capacity()) pushes_.push_back({e.t, e.t + e.duration, e.force});
  }
  Vec3 At(double t) const noexcept {
    Vec3 f = Vec3::Zero();
    for (const Push& p : pushes_)
      if (t >= p.start && t < p.end) f += p.force;
    return f;
  }

 private:
  std::vector<Push> pushes_;
};

// ---------------------------------------------------------------------------------
class Whiteboard final : public World {
 public:
  static constexpr double kX0 = 0.25, kX1 = 0.65, kY0 = -0.5, kY1 = 0.5, kZ = 0.02;
  static constexpr double kCell = 0.005, kPadRadius = 0.03, kLatency = 0.3;
  static constexpr double kDropForce = 25.0, kNear = 0.05, kGripperClose = 0.3;

  Whiteboard()
      : nx_(static_cast<int>(std::lround((kX1 - kX0) / kCell))),
        ny_(static_cast<int>(std::lround((kY1 - kY0) / kCell))),
        dirty_(static_cast<std::size_t>(nx_ * ny_), 0) {
    stains_.reserve(256);
  }

  const char* name() const noexcept override { return "whiteboard"; }
  std::vector<std::string> observation_names() const override {
    return {"eraser", "left", "stain", "at_stain"};
  }
  std::vector<std::string> target_names() const override { return {"stain", "eraser"}; }

  bool Observe(int index) const noexcept override {
    switch (index) {
      case 0:
        return eraser_held_;
      case 1:
        return left_;
      case 2:
        return SeenStain() >= 0;
      case 3: {
        // near(x, stain): within the reach's ε (5 cm) of the stain's centre on the board.
        const int s = SeenStain();
        if (s < 0) return false;
        Vec3 c = stains_[static_cast<std::size_t>(s)].centre;
        c.z() = kZ;
        return (x_ - c).norm() <= kNear;
      }
      default:
        return false;
    }
  }

  bool Target(std::string_view name, Vec3& p) const noexcept override {
    if (name == "stain") {
      int s = SeenStain();
      if (s < 0) s = LatestStain();
      if (s < 0) return false;
      p = stains_[static_cast<std::size_t>(s)].centre;
      p.z() = kZ;
      return true;
    }
    if (name == "eraser") {
      p = eraser_;
      return true;
    }
    return false;
  }

  std::vector<Surface> Surfaces() const override {
    Surface board;
    board.distance = [](const Vec3& x) {
      const bool over = x.x() >= kX0 && x.x() <= kX1 && x.y() >= kY0 && x.y() <= kY1;
      return over ? x.z() - kZ : 1.0;
    };
    board.normal = [](const Vec3&) { return Vec3(Vec3::UnitZ()); };
    return {board};
  }
  int Visuals(WorldVisual* out, int capacity) const noexcept override {
    int n = 0;
    auto add = [&](const WorldVisual& v) {
      if (n < capacity) out[n++] = v;
    };
    add(Visual(WorldVisual::Shape::kBox, "board", Vec3(0.45, 0, 0.015), Vec3(0.2, 0.5, 0.005),
               0.95f, 0.95f, 0.95f));
    for (const Stain& st : stains_) {
      if (st.removed >= 0) continue;
      const float left =
          static_cast<float>(st.cells > 0 ? static_cast<double>(st.dirty) / st.cells : 0);
      add(Visual(WorldVisual::Shape::kDisc, "stain", Vec3(st.centre.x(), st.centre.y(), kZ + 0.001),
                 Vec3(st.radius, 0, 0), 0.55f, 0.35f, 0.15f, 0.3f + 0.7f * left));
    }
    add(Visual(WorldVisual::Shape::kBox, eraser_held_ ? "eraser_held" : "eraser", eraser_,
               Vec3(0.03, 0.015, 0.01), 0.2f, 0.2f, 0.7f));
    return n;
  }

  std::string MjcfGeoms() const override {
    // A 1 cm board lying on the table, its top at z = 0.02.
    return "<geom name=\"surface0\" type=\"box\" pos=\"0.45 0 0.015\" size=\"0.2 0.5 0.005\" "
           "rgba=\"0.95 0.95 0.95 1\" contype=\"1\" conaffinity=\"1\" friction=\"0.3 0.005 "
           "0.0001\" "
           "solimp=\"0.01 0.95 0.001\"/>\n";
  }
  // Never deeper than 1 cm into the board: the CBF also bounds the pressing force.
  std::vector<WorldBarrier> Barriers() const override { return {{Vec3::UnitZ(), kZ - 0.01}}; }

  bool Accepts(const WorldEvent& e, std::string& why) const override {
    switch (e.kind) {
      case WorldEvent::Kind::kChoose:
        if (e.value == "left" || e.value == "right") return true;
        why = "the whiteboard's choice is left or right";
        return false;
      case WorldEvent::Kind::kStain:
        if (e.position.x() - e.radius >= kX0 && e.position.x() + e.radius <= kX1 &&
            e.position.y() - e.radius >= kY0 && e.position.y() + e.radius <= kY1 && e.radius > 0)
          return true;
        why = "a stain must lie on the board (x 0.25..0.65 m, y -0.5..0.5 m)";
        return false;
      case WorldEvent::Kind::kDropEraser:
      case WorldEvent::Kind::kPush:
        return true;
      default:
        why = "the whiteboard has stains, an eraser, a choice and pushes";
        return false;
    }
  }

  void Apply(const WorldEvent& e) override {
    switch (e.kind) {
      case WorldEvent::Kind::kChoose:
        left_ = e.value == "left";
        break;
      case WorldEvent::Kind::kStain:
        AddStain(e);
        break;
      case WorldEvent::Kind::kDropEraser:
        Drop(Vec3::Zero());
        break;
      case WorldEvent::Kind::kPush:
        pushes_.Add(e);
        break;
      default:
        break;
    }
  }

  void Update(const PlantState& s, double t, double dt) noexcept override {
    t_ = t;
    x_ = s.x;
    in_contact_ = s.contact_surface == 0 && s.contact_force.norm() > 1.0;
    if (in_contact_) stats_.contact_time += dt;
    // A push over the threshold knocks the eraser out (once per push: on its rising edge).
    const Vec3 push = PushForce(t);
    const bool hard = push.norm() > kDropForce;
    if (eraser_held_) {
      eraser_ = s.x;
      if (hard && !was_hard_) Drop(push);
    }
    was_hard_ = hard;
    // The gripper closes on the eraser a moment after the reach completed.
    if (closing_ >= 0 && t >= closing_) {
      closing_ = -1;
      eraser_held_ = true;
      ++stats_.pickups;
    }
    if (!in_contact_) return;
    // Sweep the cells under the pad; a stain is gone when < 5 % of it is left.
    const int r = static_cast<int>(std::ceil(kPadRadius / kCell));
    const int ci = static_cast<int>((s.x.x() - kX0) / kCell),
              cj = static_cast<int>((s.x.y() - kY0) / kCell);
    const double pad2 = kPadRadius * kPadRadius;
    for (int i = std::max(0, ci - r); i <= std::min(nx_ - 1, ci + r); ++i) {
      for (int j = std::max(0, cj - r); j <= std::min(ny_ - 1, cj + r); ++j) {
        std::uint8_t& cell = dirty_[static_cast<std::size_t>(i * ny_ + j)];
        if (cell == 0) continue;
        const double cx = kX0 + (i + 0.5) * kCell, cy = kY0 + (j + 0.5) * kCell;
        const double dx = cx - s.x.x(), dy = cy - s.x.y();
        if (dx * dx + dy * dy > pad2) continue;
        cell = 0;
        for (Stain& st : stains_) {
          const double ex = cx - st.centre.x(), ey = cy - st.centre.y();
          if (st.removed < 0 && ex * ex + ey * ey <= st.radius * st.radius) {
            if (--st.dirty < 0.05 * st.cells) {
              st.removed = t;
              ++stats_.stains_removed;
            }
          }
        }
      }
    }
  }

  void OnReached(std::string_view target, double t) override {
    if (target == "eraser" && !eraser_held_ && closing_ < 0) closing_ = t + kGripperClose;
  }
  Vec3 PushForce(double t) const noexcept override { return pushes_.At(t); }
  std::vector<WorldGoal> Goals() const override {
    return {{"stains removed", stats_.stains_removed, stats_.stains},
            {"eraser picked up after each drop", stats_.pickups, stats_.drops}};
  }
  const WorldStats& stats() const noexcept override { return stats_; }

 private:
  struct Stain {
    Vec3 centre;
    double radius, appeared, removed = -1.0;
    int cells = 0, dirty = 0;
  };

  void AddStain(const WorldEvent& e) {
    if (stains_.size() >= stains_.capacity()) return;
    Stain st{e.position, e.radius, e.t};
    for (int i = 0; i < nx_; ++i) {
      for (int j = 0; j < ny_; ++j) {
        const double cx = kX0 + (i + 0.5) * kCell, cy = kY0 + (j + 0.5) * kCell;
        if (std::hypot(cx - e.position.x(), cy - e.position.y()) <= e.radius) {
          dirty_[static_cast<std::size_t>(i * ny_ + j)] = 1;
          ++st.cells;
        }
      }
    }
    st.dirty = st.cells;
    stains_.push_back(st);
    ++stats_.stains;
  }

  // The eraser falls onto the board, thrown 12 cm along a push (straight down otherwise).
  void Drop(const Vec3& push) {
    if (!eraser_held_) return;
    eraser_held_ = false;
    closing_ = -1;
    ++stats_.drops;
    Vec3 at = x_;
    const Vec3 flat(push.x(), push.y(), 0.0);
    if (flat.norm() > 1e-9) at += 0.12 * flat.normalized();
    eraser_ = Vec3(std::clamp(at.x(), kX0 + 0.02, kX1 - 0.02),
                   std::clamp(at.y(), kY0 + 0.02, kY1 - 0.02), kZ);
  }

  // The stain the camera currently reports: appeared at least a latency ago, and its
  // removal not yet seen.
  int SeenStain() const noexcept {
    for (std::size_t i = 0; i < stains_.size(); ++i) {
      const Stain& s = stains_[i];
      if (t_ - s.appeared >= kLatency && (s.removed < 0 || t_ - s.removed < kLatency))
        return static_cast<int>(i);
    }
    return -1;
  }
  int LatestStain() const noexcept {
    for (std::size_t i = stains_.size(); i-- > 0;)
      if (stains_[i].removed < 0) return static_cast<int>(i);
    return -1;
  }

  int nx_, ny_;
  std::vector<std::uint8_t> dirty_;
  std::vector<Stain> stains_;
  Pushes pushes_;
  WorldStats stats_;
  double t_ = 0.0;
  Vec3 x_ = Vec3::Zero(), eraser_ = Vec3::Zero();
  bool eraser_held_ = true, left_ = true, in_contact_ = false, was_hard_ = false;
  double closing_ = -1.0;  // when the gripper will have closed on the eraser
};

// ---------------------------------------------------------------------------------
class Mannequin final : public World {
 public:
  static constexpr double kDryAfter = 30.0, kSqueeze = 2.0;

  const char* name() const noexcept override { return "mannequin"; }
  std::vector<std::string> observation_names() const override {
    return {"wet", "leg", "back", "human"};
  }
  std::vector<std::string> target_names() const override { return {"dip", "bowl"}; }

  bool Observe(int index) const noexcept override {
    switch (index) {
      case 0:
        return wet_;
      case 1:
        return legs_;
      case 2:
        return back_;
      case 3:
        return human_;
      default:
        return false;
    }
  }
  bool Target(std::string_view name, Vec3& p) const noexcept override {
    if (name == "dip") {
      p = Vec3(0.66, -0.08, 0.1);
      return true;
    }
    if (name == "bowl") {
      p = Vec3(0.66, -0.08, 0.25);
      return true;
    }
    return false;
  }

  // Legs: a cylinder along y (axis x 0.42, z 0.15, r 7 cm); hands: along x (axis
  // y 0.38, z 0.3, r 3.5 cm); back: z = 0.25 − 1.5 (y − 0.12)² over x 0.30..0.60,
  // y 0.04..0.22. The bowl stands clear of all three, at (0.66, −0.08).
  std::vector<Surface> Surfaces() const override {
    Surface legs, hands, back;
    legs.distance = [](const Vec3& x) {
      if (x.y() < -0.55 || x.y() > -0.05) return 1.0;
      return std::hypot(x.x() - 0.42, x.z() - 0.15) - 0.07;
    };
    legs.normal = [](const Vec3& x) {
      return Vec3(Vec3(x.x() - 0.42, 0, x.z() - 0.15).normalized());
    };
    hands.distance = [](const Vec3& x) {
      if (x.x() < 0.25 || x.x() > 0.55) return 1.0;
      return std::hypot(x.y() - 0.38, x.z() - 0.3) - 0.035;
    };
    hands.normal = [](const Vec3& x) {
      return Vec3(Vec3(0, x.y() - 0.38, x.z() - 0.3).normalized());
    };
    back.distance = [](const Vec3& x) {
      if (x.x() < 0.30 || x.x() > 0.60 || x.y() < 0.04 || x.y() > 0.22) return 1.0;
      const double dy = x.y() - 0.12, slope = -3.0 * dy;
      return (x.z() - (0.25 - 1.5 * dy * dy)) / std::sqrt(1 + slope * slope);
    };
    back.normal = [](const Vec3& x) {
      const double slope = -3.0 * (x.y() - 0.12);
      return Vec3(Vec3(0, -slope, 1).normalized());
    };
    return {legs, hands, back};
  }
  std::vector<WorldBarrier> Barriers() const override { return {{Vec3::UnitZ(), 0.03}}; }
  int Visuals(WorldVisual* out, int capacity) const noexcept override {
    int n = 0;
    auto add = [&](const WorldVisual& v) {
      if (n < capacity) out[n++] = v;
    };
    WorldVisual legs = Visual(WorldVisual::Shape::kCylinder, "legs", Vec3(0.42, -0.3, 0.15),
                              Vec3(0.07, 0.25, 0), 0.9f, 0.8f, 0.7f);
    legs.axis = Vec3::UnitY();
    add(legs);
    WorldVisual hands = Visual(WorldVisual::Shape::kCylinder, "hands", Vec3(0.4, 0.38, 0.3),
                               Vec3(0.035, 0.15, 0), 0.9f, 0.8f, 0.7f);
    hands.axis = Vec3::UnitX();
    add(hands);
    add(Visual(WorldVisual::Shape::kBox, "back", Vec3(0.45, 0.13, 0.237), Vec3(0.15, 0.09, 0.01),
               0.9f, 0.8f, 0.7f));
    add(Visual(WorldVisual::Shape::kDisc, "bowl", Vec3(0.66, -0.08, 0.06), Vec3(0.06, 0, 0), 0.3f,
               0.5f, 0.8f));
    add(Visual(WorldVisual::Shape::kSphere, wet_ ? "towel_wet" : "towel_dry", Vec3(0.0, 0.0, -1.0),
               Vec3(0.02, 0, 0), wet_ ? 0.2f : 0.9f, wet_ ? 0.4f : 0.8f, 0.9f));
    if (human_)
      add(Visual(WorldVisual::Shape::kSphere, "person", Vec3(0.8, -0.1, 0.3), Vec3(0.12, 0, 0),
                 0.9f, 0.6f, 0.5f));
    return n;
  }

  std::string MjcfGeoms() const override {
    // Legs and hands as cylinders.
    const char* contact =
        "contype=\"1\" conaffinity=\"1\" friction=\"0.3 0.005 0.0001\" solimp=\"0.01 0.95 0.001\"";
    std::string s;
    s += std::string(
             "<geom name=\"surface0\" type=\"cylinder\" pos=\"0.42 -0.3 0.15\" quat=\"0.7071068 "
             "0.7071068 0 0\" "
             "size=\"0.07 0.25\" rgba=\"0.9 0.8 0.7 1\" ") +
         contact + "/>\n";
    s += std::string(
             "<geom name=\"surface1\" type=\"cylinder\" pos=\"0.4 0.38 0.3\" quat=\"0.7071068 0 "
             "0.7071068 0\" "
             "size=\"0.035 0.15\" rgba=\"0.9 0.8 0.7 1\" ") +
         contact + "/>\n";
    // The back: a thin slab over the region of the curved surface (its top 3 mm below
    // the ridge, the mean height where the strokes run), so that reaches passing by
    // are not blocked by a body the kinematic world does not have.
    s += std::string(
             "<geom name=\"surface2\" type=\"box\" pos=\"0.45 0.13 0.237\" size=\"0.15 0.09 0.01\" "
             "rgba=\"0.9 0.8 0.7 1\" ") +
         contact + "/>\n";
    s += "<geom name=\"bowl\" type=\"cylinder\" pos=\"0.66 -0.08 0.03\" size=\"0.06 0.03\" "
         "rgba=\"0.3 0.5 0.8 1\" "
         "contype=\"0\" conaffinity=\"0\"/>\n";
    return s;
  }

  bool Accepts(const WorldEvent& e, std::string& why) const override {
    switch (e.kind) {
      case WorldEvent::Kind::kChoose:
        if (e.value == "legs" || e.value == "hands") return true;
        why = "the mannequin's choice is legs or hands";
        return false;
      case WorldEvent::Kind::kGesture:
        if (e.value == "back" || e.value == "none") return true;
        why = "a gesture is back or none";
        return false;
      case WorldEvent::Kind::kPerson:
        if (e.value == "enter" || e.value == "leave") return true;
        why = "a person does enter or leave";
        return false;
      case WorldEvent::Kind::kDryTowel:
      case WorldEvent::Kind::kPush:
        return true;
      default:
        why = "the mannequin has a choice, gestures, a person, a towel and pushes";
        return false;
    }
  }
  void Apply(const WorldEvent& e) override {
    switch (e.kind) {
      case WorldEvent::Kind::kChoose:
        legs_ = e.value == "legs";
        break;
      case WorldEvent::Kind::kGesture:
        back_ = e.value == "back";
        break;
      case WorldEvent::Kind::kPerson:
        if (e.value == "enter" && !human_) ++stats_.visits;
        human_ = e.value == "enter";
        squeeze_end_ = -1;
        break;
      case WorldEvent::Kind::kDryTowel:
        wet_ = false;
        break;
      case WorldEvent::Kind::kPush:
        pushes_.Add(e);
        break;
      default:
        break;
    }
  }
  void Update(const PlantState& s, double t, double dt) noexcept override {
    if (s.contact_surface >= 0 && s.contact_force.norm() > 1.0) stats_.contact_time += dt;
    if (wet_ && t - last_dip_ >= kDryAfter) wet_ = false;
    if (squeeze_end_ >= 0 && t >= squeeze_end_) {
      human_ = false;
      squeeze_end_ = -1;
      ++stats_.squeezes;
    }
  }
  void OnReached(std::string_view target, double t) override {
    if (target == "dip") {
      wet_ = true;
      last_dip_ = t;
      ++stats_.dips;
    } else if (target == "bowl" && human_ && squeeze_end_ < 0) {
      squeeze_end_ = t + kSqueeze;
    }
  }
  Vec3 PushForce(double t) const noexcept override { return pushes_.At(t); }
  std::vector<WorldGoal> Goals() const override {
    return {{"towel brought to each person who came", stats_.squeezes, stats_.visits}};
  }
  const WorldStats& stats() const noexcept override { return stats_; }

 private:
  Pushes pushes_;
  WorldStats stats_;
  bool wet_ = true, legs_ = true, back_ = false, human_ = false;
  double last_dip_ = 0.0, squeeze_end_ = -1.0;
};

}  // namespace

std::unique_ptr<World> MakeWorld(std::string_view name) {
  if (name == "whiteboard") return std::make_unique<Whiteboard>();
  if (name == "mannequin") return std::make_unique<Mannequin>();
  return nullptr;
}

std::vector<std::string> WorldNames() { return {"whiteboard", "mannequin"}; }

}  // namespace rtlplan::sim
