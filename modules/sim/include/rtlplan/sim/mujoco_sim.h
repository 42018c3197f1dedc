#pragma once
/// @file
/// The MuJoCo 2.2.2 plant (Debian's libmujoco-dev; built only when it is found):
/// full rigid-body dynamics of the Panda under the passive-DS impedance
/// controller at 1 kHz, with real contact between the wiping pad and the world.
///
/// The model is our own MJCF, written from the facts of docs/robot.md: bodies
/// on the modified-DH frames (pos = (a, −d sin α, d cos α), quat = (cos α/2,
/// sin α/2, 0, 0), hinge about z), Gaz et al.'s inertials, joint armature 0.1 and
/// damping 0.5, torque motors ±87/±12 N·m, a 0.35 kg tool turned −45° about the
/// flange with a box pad whose face is the TCP, the world's surfaces as primitive
/// geoms, and the contact settings that keep sliding contact stable (elliptic
/// cone, solimp 0.01 0.95 0.001 on pad and surfaces, μ = 0.3; 1 ms Euler steps).
///
/// Each step: R_d turned by ω_ref (plant.h), mj_step1, then the controller (passive
/// DS on ẋ_ref with the site Jacobian, M from mj_fullM, C q̇ + g from qfrc_bias,
/// tracking R_d with ω_d = ω_ref, null-space posture, torque-rate limit), a person's
/// push as an external force on the tool body, then mj_step2. Contact force: the
/// sum of the pad's contacts.
/// Allocates: at construction.  `Step` is real-time safe.
#include <memory>
#include <string>

#include "rtlplan/control/controller.h"
#include "rtlplan/sim/plant.h"
#include "rtlplan/sim/world.h"

namespace rtlplan::sim {

/// Whether this build has the MuJoCo backend.
bool MujocoAvailable() noexcept;

struct MujocoSimConfig {
  double tool_length = 0.12;  ///< flange to pad face, m (as the kinematic plant)
  control::PassiveDsGains gains;
};

/// The MJCF of the Panda with its tool and the world's geometry (for tests and for
/// users who want to load it elsewhere).
std::string MakeMjcf(const World& world, const MujocoSimConfig& config = {});

class MujocoSim final : public Plant {
 public:
  /// @throws std::runtime_error when MuJoCo is not built in or the model fails to load.
  explicit MujocoSim(const World& world, const MujocoSimConfig& config = {});
  ~MujocoSim() override;

  void Reset(const control::Joint7& q) override;
  void Step(const PlantCommand& command, double dt) noexcept override;
  const PlantState& state() const noexcept override { return state_; }
  void SetSurfaces(std::vector<Surface> surfaces) override { surfaces_ = std::move(surfaces); }
  const char* name() const noexcept override { return "mujoco"; }

  /// Tool pose computed by MuJoCo at q (forward kinematics only), for the DH check.
  void SitePose(const control::Joint7& q, Vec3& position, Mat3& rotation);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  PlantState state_;
  std::vector<Surface> surfaces_;
};

}  // namespace rtlplan::sim
