#pragma once
/// @file
/// A task's surroundings as data: everything the closed loop needs to know about
/// the world around the robot, read from a scene file (runtime/scene_file.h) and
/// simulated by `SceneWorld`. Units: m, s, N; colours RGBA in [0, 1].
///
/// - Bodies: boxes, planes, spheres, cylinders, capsules and curved patches, each
///   possibly a `contact` surface (the pad presses on it and the force is
///   reported), `wipeable` (a coverage map; stains on it go only when swept in
///   contact, and a camera reports them after a latency), an `obstacle` (the motion
///   planner keeps a barrier with a margin), and movable by events.
/// - Objects with state: holdables (held by the gripper, knocked out by a push
///   over a force, picked up by a completed reach), timers (run for a duration
///   after a start), flags (set and cleared by events or completed reaches),
///   choices among named options, people (present or not, with bodies that are
///   obstacles, served by a completed reach).
/// - Targets by name (fixed points, the stain a camera sees, where a holdable
///   lies, a person's body), observations by name, each from a provider, and the
///   parameters of seeded random events over the scene's own event kinds.
///
/// Plain data. Allocates: as its containers.  Throws: never.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "rtlplan/core/math.h"

namespace rtlplan::sim {

/// A geometric primitive.
struct Shape {
  enum class Kind : std::uint8_t { kBox, kPlane, kSphere, kCylinder, kCapsule, kPatch };
  Kind kind = Kind::kBox;
  Vec3 center = Vec3::Zero();  ///< box, sphere, cylinder, capsule, patch: centre; plane: a point
  Vec3 half = Vec3::Zero();    ///< box: half extents; patch: half extents in x and y
  Vec3 axis = Vec3::UnitZ();   ///< cylinder, capsule: unit axis; plane: unit normal (outward)
  double radius = 0.0;         ///< sphere, cylinder, capsule
  double half_length = 0.0;    ///< cylinder, capsule: along the axis
  /// patch: the surface z = center.z + cx (x − center.x)² + cy (y − center.y)²,
  /// over |x − center.x| ≤ half.x, |y − center.y| ≤ half.y.
  double curvature_x = 0.0, curvature_y = 0.0;
};

/// The top of a body for things lying on it: z of the upper face (box, patch's
/// centre, plane's point, sphere's or cylinder's top).
double TopOf(const Shape& s) noexcept;

struct Wipeable {
  double cell = 0.005;         ///< coverage-map cell, m
  double pad_radius = 0.03;    ///< what the pad sweeps, m
  double remove_below = 0.05;  ///< a stain is gone when less than this share is left
  double latency = 0.3;        ///< s before the camera reports a stain or its removal
  double contact_force = 1.0;  ///< N of contact that counts as sweeping
};

struct Body {
  std::string name{};
  Shape shape;
  std::array<float, 4> rgba = {0.8f, 0.8f, 0.8f, 1.0f};
  bool contact = false;               ///< a surface the pad presses on
  std::optional<Wipeable> wipeable;   ///< stains on it (a contact surface)
  std::optional<double> obstacle;     ///< a barrier with this margin, m (negative: may press in)
  std::optional<Shape> mujoco_shape;  ///< MuJoCo's collision stand-in (patches have none)
};

struct Holdable {
  std::string name{};
  Vec3 half = Vec3(0.03, 0.015, 0.01);  ///< its box, m
  std::array<float, 4> rgba = {0.2f, 0.2f, 0.7f, 1.0f};
  bool held = true;              ///< in the gripper at the start
  Vec3 position = Vec3::Zero();  ///< where it lies when not held at the start
  double drop_force = 25.0;      ///< a push harder than this knocks it out, N
  double throw_distance = 0.12;  ///< it lands this far along the push, m
  std::string lands_on{};        ///< the body it falls onto (clamped to its top)
  std::string picked_by{};       ///< the reach target whose completion grips it
  double pickup_delay = 0.3;     ///< the gripper closes this long after, s
  /// Handed over: when this person is served while it is held, the gripper lets it go
  /// to them; a new one then waits at `restock` (if given).
  std::string handed_to{};
  std::optional<Vec3> restock;  ///< m
};

struct Timer {
  std::string name{};
  double duration = 30.0;    ///< it stops this long after it started, s
  bool running = false;      ///< at the start
  std::string started_by{};  ///< the reach target whose completion (re)starts it
};

struct Flag {
  std::string name{};
  bool value = false;        ///< at the start
  std::string set_by{};      ///< a reach target whose completion sets it ("" none)
  std::string cleared_by{};  ///< a reach target whose completion clears it
};

struct Choice {
  std::string name{};
  std::vector<std::string> options{};
  std::string initial{};
};

struct Person {
  std::string name{};
  std::vector<Body> bodies{};  ///< obstacles while present (moved by `move` events)
  bool present = false;        ///< at the start
  std::string served_by{};     ///< the reach target whose completion serves them
  double leaves_after = 2.0;   ///< they leave this long after being served, s
};

struct Target {
  enum class Kind : std::uint8_t { kPoint, kStain, kHoldable, kPersonBody };
  std::string name{};
  Kind kind = Kind::kPoint;
  Vec3 point = Vec3::Zero();   ///< kPoint
  std::string of{};            ///< the wipeable body, holdable or person
  std::string body{};          ///< kPersonBody: which of the person's bodies
  Vec3 offset = Vec3::Zero();  ///< added to where the target is, m
};

struct Observation {
  enum class Kind : std::uint8_t {
    kNear,     ///< the tool within `within` of target `of`
    kHolding,  ///< holdable `of` is held
    kDirty,    ///< wipeable body `of` has a stain the camera sees
    kTimer,    ///< timer `of` is running
    kExpired,  ///< timer `of` is not running
    kFlag,     ///< flag `of` is set
    kChoice,   ///< choice `of` is `option`
    kPresent,  ///< person `of` is present
    kInside,   ///< body `body` of person `of` lies inside the box [min, max]
  };
  std::string name{};
  Kind kind = Kind::kFlag;
  std::string of{}, option{}, body{};
  double within = 0.05;  ///< kNear: it turns on within this distance, m
  double leave = 0.10;   ///< kNear: and off again only beyond this one (>= within), m
  /// s a change of the underlying value must last before it is reported (0: at once);
  /// a flicker shorter than this is not seen.
  double debounce = 0.0;
  Vec3 min = Vec3::Zero(), max = Vec3::Zero();  ///< kInside
  double latency = 0.0;                         ///< s the value lags the world's
};

/// Parameters of the seeded random events of each kind (the scenario says how many).
struct RandomKinds {
  std::string stain_on{};                 ///< wipeable body for random stains
  double stain_radius[2] = {0.02, 0.03};  ///< m
  double stain_inset = 0.02;              ///< kept from the body's edge beyond the radius, m
  double push_force[2] = {5.0, 20.0};     ///< horizontal N
  double push_up[2] = {0.0, 5.0};         ///< vertical N
  double push_duration[2] = {0.2, 0.5};   ///< s
  std::string choose{};                   ///< the choice random choices change
  std::string drop{};                     ///< the holdable random drops knock out
  /// A flag random sets raise, and how long it stays up before the schedule lowers it
  /// again (hold[0] < 0: the schedule never lowers it; a reach may, `cleared_by`).
  struct Set {
    std::string flag{};
    double hold[2] = {5.0, 15.0};  ///< s
  };
  std::vector<Set> sets;
  std::string enter{};            ///< the person random visits bring
  double stay[2] = {-1.0, -1.0};  ///< s they stay before leaving; < 0: until served
  std::string expire{};           ///< the timer random events stop ("dry")
  /// A body (or "person/body") random moves take somewhere in a box, over a duration.
  struct Move {
    std::string body{};
    Vec3 min = Vec3::Zero(), max = Vec3::Zero();  ///< m
    double duration[2] = {0.5, 2.0};              ///< s
  };
  std::vector<Move> moves;
};

struct Scene {
  /// What the scene format accepts (docs/scene-format.md), and the stains a world keeps.
  static constexpr int kMaxBodies = 64, kMaxHoldables = 16, kMaxPeople = 16, kMaxPersonBodies = 8,
                       kMaxStains = 256, kMaxNameBytes = 64;
  std::string source{};  ///< the scene file
  std::string name{};
  Vec3 workspace_min = Vec3(0.15, -0.7, -0.8), workspace_max = Vec3(0.8, 0.7, 0.8);  ///< m
  std::vector<Body> bodies;
  std::vector<Holdable> holdables;
  std::vector<Timer> timers;
  std::vector<Flag> flags;
  std::vector<Choice> choices;
  std::vector<Person> people;
  std::vector<Target> targets;
  std::vector<Observation> observations;
  RandomKinds random;

  int BodyIndex(const std::string& name) const noexcept;
  int HoldableIndex(const std::string& name) const noexcept;
  int TimerIndex(const std::string& name) const noexcept;
  int FlagIndex(const std::string& name) const noexcept;
  int ChoiceIndex(const std::string& name) const noexcept;
  int PersonIndex(const std::string& name) const noexcept;
  int TargetIndex(const std::string& name) const noexcept;
  int ObservationIndex(const std::string& name) const noexcept;
  /// The choice that has `option` (-1: none, or more than one).
  int ChoiceWithOption(const std::string& option) const noexcept;
};

}  // namespace rtlplan::sim
