#pragma once
/// @file
/// The robot's surroundings as the closed loop sees them: observations for the task
/// planner, targets for reach tasks, contact surfaces for the plant, obstacles for
/// the motion planner, what to draw, and events that change them.
///
/// `SceneWorld` (scene_world.h) is the one implementation: it simulates any scene
/// file. A real robot's adapter would implement this interface from its sensors.
///
/// Events (`WorldEvent`) are one vocabulary for the scenario files, the dashboard's
/// commands, the logs and the report (runtime/events.h reads and writes them):
/// choose an option, set or clear a flag, a stain on a wipeable body, drop a
/// holdable, a push on the tool, move a body, stop a timer (`dry`), a person enters
/// or leaves.
///
/// Units: m, s, N. Allocates: at construction and in Apply.  `Update`, `Observe`,
/// `Target`, `PushForce`, `Visuals` and `ObstacleShape` are real-time safe.
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "rtlplan/core/math.h"
#include "rtlplan/sim/plant.h"
#include "rtlplan/sim/scene.h"

namespace rtlplan::sim {

struct WorldEvent {
  enum class Kind : std::uint8_t {
    kChoose,
    kSet,
    kStain,
    kDrop,
    kPush,
    kMove,
    kDry,
    kEnter,
    kLeave
  };
  double t = 0.0;
  Kind kind = Kind::kChoose;
  std::string name;              ///< what it is about: the choice, flag, wipeable body, holdable,
                                 ///< body (or "person/body") to move, timer, or person
  std::string value;             ///< kChoose: the option
  bool flag = true;              ///< kSet: set (true) or clear (false)
  Vec3 position = Vec3::Zero();  ///< kStain: centre (x, y; z ignored); kMove: where to, m
  double radius = 0.03;          ///< kStain, m
  Vec3 force = Vec3::Zero();     ///< kPush, N
  double duration = 0.3;         ///< kPush: how long, s; kMove: how long the move takes, s
};

/// How many kinds there are (kChoose = 0 to kLeave).
inline constexpr int kEventKindCount = static_cast<int>(WorldEvent::Kind::kLeave) + 1;

/// "choose", "set", "stain", "drop", "push", "move", "dry", "enter", "leave": the one
/// spelling the scenario files, the event codec, the recordings and the page use.
const char* EventKindName(WorldEvent::Kind kind) noexcept;

/// An obstacle the motion planner keeps a barrier around: its shape now (moving
/// ones change), the margin, and whether it belongs to a person.
struct Obstacle {
  std::string name;
  Shape shape;
  double margin = 0.0;
  bool person = false;
  bool moves = false;  ///< its shape may change during the run
};

/// Something to draw (the dashboard): a box, a disc on a surface, a cylinder along
/// an axis, a sphere, a capsule, or a patch (drawn as its box).
struct WorldVisual {
  enum class Shape : std::uint8_t { kBox, kDisc, kCylinder, kSphere, kCapsule, kPatch };
  enum class Role : std::uint8_t { kBody, kStain, kHoldable, kPerson };
  Shape shape = Shape::kBox;
  Role role = Role::kBody;
  /// What it draws, by its index in the scene: a body's (a stain: the body it is on), a
  /// holdable's or a person's, by `role` (the scene holds the name, whatever its length).
  std::uint16_t index = 0;
  Vec3 position = Vec3::Zero();  ///< centre, m
  Vec3 size = Vec3::Zero();      ///< box/patch: half-extents; disc/sphere: radius in x;
                                 ///< cylinder/capsule: radius, half-length
  Vec3 axis = Vec3::UnitZ();     ///< cylinder/capsule axis
  float rgba[4] = {0.8f, 0.8f, 0.8f, 1.0f};
  bool held = false;  ///< a holdable in the gripper
};

/// The most visuals a world of any scene the format accepts draws at once: every body, a
/// stain on them for each the world keeps, every holdable, every person's every body.
inline constexpr int kMaxVisuals = Scene::kMaxBodies + Scene::kMaxStains + Scene::kMaxHoldables +
                                   Scene::kMaxPeople * Scene::kMaxPersonBodies;

/// A visual's name: the scene's name of what it draws ("" if the index is not the scene's).
const std::string& VisualName(const Scene& scene, const WorldVisual& v) noexcept;

struct WorldStats {
  double contact_time = 0.0;  ///< s in contact with a surface
};

/// Something the task is for, counted by the world: done `achieved` of `total`
/// times (the run's verdict holds when they are equal).
struct WorldGoal {
  std::string what;  ///< e.g. "stains removed on board"
  int achieved = 0, total = 0;
};

class World {
 public:
  virtual ~World() = default;
  virtual const char* name() const noexcept = 0;
  /// The scene it simulates.
  virtual const Scene& scene() const noexcept = 0;
  /// The observations it provides, by name; `Observe(i)` is the i-th one's value.
  virtual std::vector<std::string> observation_names() const = 0;
  virtual bool Observe(int index) const noexcept = 0;
  /// Position of a named reach target now; false if the world has no such target.
  virtual bool Target(std::string_view name, Vec3& position) const noexcept = 0;
  virtual std::vector<std::string> target_names() const = 0;
  /// Contact surfaces for the plant; surface i is contact body i (in scene order).
  virtual std::vector<Surface> Surfaces() const = 0;
  /// The obstacles, and (real-time) the current shape of obstacle i.
  virtual std::vector<Obstacle> Obstacles() const = 0;
  virtual Shape ObstacleShape(int index) const noexcept = 0;
  /// Whether an event makes sense here; the reason if not.
  virtual bool Accepts(const WorldEvent& e, std::string& why) const = 0;
  /// Applies an event at its time. Returns nullptr when it changed the world, else why
  /// it changed nothing (static text, e.g. "the person is already present": an entry
  /// while present neither starts a visit nor cancels one being served).
  virtual const char* Apply(const WorldEvent& e) noexcept = 0;
  /// After a plant step ending at time t. Real-time safe.
  virtual void Update(const PlantState& s, double t, double dt) noexcept = 0;
  /// A reach behaviour to `target` completed at time t (a gripper closes, a timer
  /// starts, a flag clears, a person is served).
  virtual void OnReached(std::string_view target, double t) noexcept = 0;
  /// The tool is still within a completed reach to `target` at time t, chosen again: a
  /// person it serves who came since is served now (nothing else a completion does is
  /// done twice). Real-time safe.
  virtual void OnStillAt(std::string_view target, double t) noexcept = 0;
  /// The push a person applies to the tool at time t, N.
  virtual Vec3 PushForce(double t) const noexcept = 0;
  virtual const WorldStats& stats() const noexcept = 0;
  /// The task's goals as this world counts them so far.
  virtual std::vector<WorldGoal> Goals() const = 0;
  /// The smallest distance from `x` to a present person's body, m (+inf: nobody).
  virtual double DistanceToPeople(const Vec3& x) const noexcept = 0;
  /// What to draw now, into `out` (at most `capacity`); returns how many. Real-time safe.
  virtual int Visuals(WorldVisual* out, int capacity) const noexcept = 0;
  /// Its surfaces as MJCF geoms (name prefix "surface"), for the MuJoCo plant; the
  /// i-th geom is surface i.
  virtual std::string MjcfGeoms() const = 0;
};

/// The signed distance from x to a shape's surface (> 0 outside) and the outward
/// normal there (for contact surfaces; patches and planes included).
double SignedDistance(const Shape& s, const Vec3& x) noexcept;
Vec3 OutwardNormal(const Shape& s, const Vec3& x) noexcept;
/// The distance from x to a solid (a person's body: a sphere, a capsule or cylinder, a
/// box), 0 inside a box; other kinds as SignedDistance. The world's people checks, the
/// recorder's verdicts and the frames use this one.
double SolidDistance(const Shape& s, const Vec3& x) noexcept;

}  // namespace rtlplan::sim
