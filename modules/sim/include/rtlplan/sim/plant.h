#pragma once
/// @file
/// The robot as the runtime sees it, whether simulated or real: it takes the
/// output stage's ẋ_ref (and, in simulation, a person's push on the tool) and
/// reports joints, tool pose and contact. The tool's orientation follows a desired
/// orientation R_d, the tool's at Reset, which each Step first turns by the
/// commanded ω_ref (R_d ← Exp(ω_ref dt) R_d); ω_ref = 0 holds it.
///
/// Contact surfaces come from the world: each is a signed distance to the surface
/// (> 0 outside) with its outward normal. Units: m, s, N.
/// Allocates: at setup.  `Step` is real-time safe.
#include <functional>
#include <vector>

#include "rtlplan/control/panda.h"
#include "rtlplan/core/math.h"

namespace rtlplan::sim {

struct PlantState {
  double t = 0.0;                                ///< s
  control::Joint7 q = control::Joint7::Zero();   ///< rad
  control::Joint7 dq = control::Joint7::Zero();  ///< rad/s
  Vec3 x = Vec3::Zero();                         ///< tool centre point, m
  Vec3 x_dot = Vec3::Zero();                     ///< m/s
  Mat3 rotation = Mat3::Identity();              ///< tool orientation
  Mat3 rotation_desired = Mat3::Identity();      ///< the orientation the plant tracks
  Vec3 contact_force = Vec3::Zero();             ///< force of the surfaces on the tool, N
  int contact_surface = -1;                      ///< index of the surface touched, -1: none
  bool at_joint_limit = false;                   ///< a joint was held at its limit this step
  /// The Cartesian force the controller commands at the tool, N: MuJoCo, the passive
  /// DS's F_lin; kinematic, what holds the commanded velocity against the surfaces and
  /// a push (−contact_force − push_force).
  Vec3 command_force = Vec3::Zero();
};

struct PlantCommand {
  Vec3 x_ref_dot = Vec3::Zero();   ///< m/s
  Vec3 push_force = Vec3::Zero();  ///< external force on the tool (a person), N
  Vec3 omega_ref = Vec3::Zero();   ///< rad/s, spatial (base frame)
};

/// A contact surface: signed distance (m, > 0 outside) and outward unit normal at x.
struct Surface {
  std::function<double(const Vec3&)> distance;
  std::function<Vec3(const Vec3&)> normal;
};

class Plant {
 public:
  virtual ~Plant() = default;
  virtual void Reset(const control::Joint7& q) = 0;
  /// Advances by dt. Real-time safe.
  virtual void Step(const PlantCommand& command, double dt) noexcept = 0;
  virtual const PlantState& state() const noexcept = 0;
  virtual void SetSurfaces(std::vector<Surface> surfaces) = 0;
  virtual const char* name() const noexcept = 0;
};

}  // namespace rtlplan::sim
