#pragma once
/// @file
/// The built-in plant: the Panda as an ideal velocity tracker (docs/robot.md §5).
/// Each step solves damped-least-squares resolved rate,
///
///     q̇ = Jᵀ (J Jᵀ + μ² I)⁻¹ [v; ω],   ω = ω_ref + k_R rotvec(R_d Rᵀ),
///
/// after turning R_d by ω_ref (plant.h; ω_ref = 0 holds the tool as it was at
/// Reset), scales q̇ into the joint velocity limits, integrates, and holds q
/// inside its limits.
/// The tool velocity v is ẋ_ref plus what a person's push F does to a passive-DS
/// arm (F / λ: the push is met by damping λ, docs/robot.md §3). Surfaces stop
/// the tool: the velocity component into a touched surface is removed and becomes
/// the contact force λ₀ · (speed into the surface) along the normal — what the
/// impedance controller would press with. Deterministic; about 1 µs per step.
/// Allocates: at setup.  `Step` is real-time safe.
#include "rtlplan/sim/plant.h"

namespace rtlplan::sim {

struct KinematicSimConfig {
  double tool_length = 0.12;        ///< flange to pad face, m
  double damping = 0.02;            ///< μ of the damped least squares
  double orientation_gain = 5.0;    ///< k_R, 1/s
  double push_damping = 150.0;      ///< λ met by a push, N·s/m
  double contact_damping = 150.0;   ///< λ₀ turning speed into a surface into force, N·s/m
  double contact_tolerance = 1e-3;  ///< touching within this distance, m
  double joint_margin = 0.02;       ///< kept from each joint limit, rad
};

class KinematicSim final : public Plant {
 public:
  explicit KinematicSim(const KinematicSimConfig& config = {});

  /// Joints to q; the tool orientation there becomes R_d.
  void Reset(const control::Joint7& q) override;
  void Step(const PlantCommand& command, double dt) noexcept override;
  const PlantState& state() const noexcept override { return state_; }
  void SetSurfaces(std::vector<Surface> surfaces) override { surfaces_ = std::move(surfaces); }
  const char* name() const noexcept override { return "kinematic"; }
  const control::PandaModel& model() const noexcept { return panda_; }

 private:
  KinematicSimConfig config_;
  control::PandaModel panda_;
  PlantState state_;
  control::PandaPose pose_;          // kinematics at state_.q
  Quat desired_ = Quat::Identity();  // R_d
  std::vector<Surface> surfaces_;
};

}  // namespace rtlplan::sim
