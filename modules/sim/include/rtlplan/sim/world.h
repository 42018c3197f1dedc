#pragma once
/// @file
/// The simulated worlds of the paper's experiments (§V, Fig. 4 and 5) and the
/// observations they give the task planner.
///
/// Whiteboard (`whiteboard`): a board lying on the table (x 0.25–0.65 m,
/// y −0.5–0.5 m, surface z = 0.02 m). Stains have a centre and a radius and
/// disappear only when the pad has swept them in contact (a 5 mm coverage map:
/// removed when less than 5 % of their cells are still dirty). A camera reports a
/// stain after a detection latency (0.3 s), and its removal after the same. The
/// gripper holds an eraser; it drops when the tool is pushed harder than 25 N or
/// when a script says so (once per push), lands on the board 12 cm along the push,
/// and is picked up when the reach to it completes and the gripper has closed (0.3 s). The user
/// chooses the left or the right half. Observations: `eraser`, `left`, `stain`, `at_stain` (near(x,
/// stain): within 5 cm of its centre on the board, the reach's ε). Reach targets: `stain`,
/// `eraser`.
///
/// Mannequin (`mannequin`): legs and hands as cylinders and the back as a curved
/// surface the pad follows; a towel that dries 30 s after it was dipped; a bowl to
/// dip it in; a person who comes to the bowl to squeeze the towel (and leaves 2 s
/// after the robot brought it). Observations: `wet`, `leg` (the user chose the legs,
/// else the hands), `back` (the person gestures at the back), `human`. Reach
/// targets: `dip` (into the bowl), `bowl` (over it, for the person).
///
/// Events (`WorldEvent`) come from the scenario's timeline or its random schedule.
/// Units: m, s, N. Allocates: at construction and in Apply.  `Update` is real-time safe.
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "rtlplan/core/math.h"
#include "rtlplan/sim/plant.h"

namespace rtlplan::sim {

struct WorldEvent {
  enum class Kind { kChoose, kStain, kDropEraser, kPush, kGesture, kPerson, kDryTowel };
  double t = 0.0;
  Kind kind = Kind::kChoose;
  std::string value;  ///< kChoose: left|right|legs|hands; kGesture: back|none; kPerson: enter|leave
  Vec3 position = Vec3::Zero();  ///< kStain: centre (z ignored), m
  double radius = 0.03;          ///< kStain, m
  Vec3 force = Vec3::Zero();     ///< kPush, N
  double duration = 0.3;         ///< kPush, s
};

/// A safety half-space n·x ≥ d the world asks the motion planner to keep.
struct WorldBarrier {
  Vec3 normal = Vec3::UnitZ();
  double offset = 0.0;
};

/// Something to draw (the dashboard): a box, a disc on a surface, a cylinder along
/// an axis, or a sphere.
struct WorldVisual {
  enum class Shape : std::uint8_t { kBox, kDisc, kCylinder, kSphere };
  Shape shape = Shape::kBox;
  char name[12] = {};            ///< "board", "stain", "eraser", "legs", "bowl", "person", ...
  Vec3 position = Vec3::Zero();  ///< centre, m
  Vec3 size =
      Vec3::Zero();  ///< box: half-extents; disc/sphere: radius in x; cylinder: radius, half-length
  Vec3 axis = Vec3::UnitZ();  ///< cylinder axis
  float rgba[4] = {0.8f, 0.8f, 0.8f, 1.0f};
};

struct WorldStats {
  int stains = 0, stains_removed = 0;  ///< appeared / swept away
  int drops = 0, pickups = 0;          ///< eraser
  int dips = 0, squeezes = 0;          ///< towel
  int visits = 0;                      ///< a person came to the bowl
  double contact_time = 0.0;           ///< s in contact with a surface
};

/// Something the task is for, counted by the world: done `achieved` of `total`
/// times (the run's verdict holds when they are equal).
struct WorldGoal {
  std::string what;  ///< e.g. "stains removed"
  int achieved = 0, total = 0;
};

class World {
 public:
  virtual ~World() = default;
  virtual const char* name() const noexcept = 0;
  /// The observations it provides, by name; `Observe(i)` is the i-th one's value.
  virtual std::vector<std::string> observation_names() const = 0;
  virtual bool Observe(int index) const noexcept = 0;
  /// Position of a named reach target now; false if the world has no such target.
  virtual bool Target(std::string_view name, Vec3& position) const noexcept = 0;
  virtual std::vector<std::string> target_names() const = 0;
  virtual std::vector<Surface> Surfaces() const = 0;
  virtual std::vector<WorldBarrier> Barriers() const = 0;
  /// Whether an event kind (and its value) makes sense here; the reason if not.
  virtual bool Accepts(const WorldEvent& e, std::string& why) const = 0;
  /// Applies an event at its time.
  virtual void Apply(const WorldEvent& e) = 0;
  /// After a plant step ending at time t. Real-time safe.
  virtual void Update(const PlantState& s, double t, double dt) noexcept = 0;
  /// A reach behaviour to `target` completed at time t (the gripper closes, the towel dips…).
  virtual void OnReached(std::string_view target, double t) = 0;
  /// The push a person applies to the tool at time t, N.
  virtual Vec3 PushForce(double t) const noexcept = 0;
  virtual const WorldStats& stats() const noexcept = 0;
  /// The task's goals as this world counts them so far.
  virtual std::vector<WorldGoal> Goals() const = 0;
  /// What to draw now, into `out` (at most `capacity`); returns how many. Real-time safe.
  virtual int Visuals(WorldVisual* out, int capacity) const noexcept = 0;
  /// Its surfaces as MJCF geoms (name prefix "surface"), for the MuJoCo plant; the
  /// i-th geom is surface i.
  virtual std::string MjcfGeoms() const = 0;
};

/// "whiteboard" or "mannequin"; nullptr for another name.
std::unique_ptr<World> MakeWorld(std::string_view name);
std::vector<std::string> WorldNames();

}  // namespace rtlplan::sim
