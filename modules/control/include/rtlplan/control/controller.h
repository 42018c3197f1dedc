#pragma once
/// @file
/// From the motion planner's ẋ_ref to joint torques, and what keeps that safe.
///
/// `PassiveDsController`: the passive-DS impedance controller of Kronander and
/// Billard (the paper's [28]), as the authors run it on the Panda
/// (docs/robot.md §3):
///
///     F_lin = D(v_d) (v_d − ẋ),   D = Q diag(λ0, λ1, λ1) Qᵀ,  Q e1 = v_d / |v_d|
///     F_rot = K_r rotvec(R_d Rᵀ) + D_r (ω_d − ω)        (orientation tracked)
///     τ = Jᵀ [F_lin; F_rot] + b(q, q̇) + N (K_ns (q_ns − q) − D_ns q̇)
///     N = I − Jᵀ J̄ᵀ,  J̄ = M⁻¹ Jᵀ (J M⁻¹ Jᵀ)⁻¹             (dynamically consistent null space)
///
/// damping aligned with the desired velocity (λ0 tracks it, λ1 yields to people
/// pushing across it), then each torque clipped to τ_max and its change to
/// τ̇_max·dt (1 N·m per 1 ms sample). Inputs: q, q̇ (rad, rad/s), the 6×7 Jacobian,
/// M (7×7) and b = C q̇ + g (7) from the plant, v_d (m/s), the desired orientation
/// R_d and angular velocity ω_d (rad/s, spatial: base frame; R_d is expected to
/// move at ω_d, and ω_d = 0 holds R_d). Output: τ (N·m).
///
/// `CommandShaper`: the output stage between the motion planner and the robot.
/// Keeps ẋ_ref and ω_ref within the Franka's Cartesian velocity, acceleration and
/// jerk limits, translational and rotational each with its own (the jerk limit to
/// within 20 % on the sample that lands on a new target), and is the watchdog:
/// when no command has come for `timeout` s it brings the arm to rest (within the
/// same limits) and says so.
///
/// Allocates: nothing.  `Compute` and `Shape` are real-time safe.
#include <cstdint>

#include "rtlplan/control/panda.h"

namespace rtlplan::control {

struct PassiveDsGains {
  double lambda0 = 150.0;       ///< damping along v_d, N·s/m
  double lambda1 = 150.0;       ///< damping across v_d, N·s/m
  double rot_stiffness = 50.0;  ///< K_r, N·m/rad
  double rot_damping = 5.0;     ///< D_r, N·m·s/rad
  double ns_stiffness = 2.0;    ///< K_ns, N·m/rad
  double ns_damping = 1.0;      ///< D_ns, N·m·s/rad
};

class PassiveDsController {
 public:
  explicit PassiveDsController(const PassiveDsGains& gains = {},
                               const PandaLimits& limits = PandaDefaultLimits());

  struct Input {
    Joint7 q = Joint7::Zero(), dq = Joint7::Zero();
    Mat67 jacobian = Mat67::Zero();
    Mat7 mass = Mat7::Identity();
    Joint7 bias = Joint7::Zero();              ///< C(q, q̇) q̇ + g(q)
    Mat3 rotation = Mat3::Identity();          ///< current tool orientation
    Vec3 v_desired = Vec3::Zero();             ///< ẋ_ref, m/s
    Mat3 rotation_desired = Mat3::Identity();  ///< R_d
    Vec3 w_desired = Vec3::Zero();             ///< ω_ref, rad/s (spatial)
    Joint7 q_nullspace = Joint7::Zero();       ///< posture for the null space
    Vec3 force_external = Vec3::Zero();        ///< unused by the law; for logs
  };

  /// τ for this sample of length dt (s). Real-time safe.
  Joint7 Compute(const Input& in, double dt) noexcept;
  /// The Cartesian force the last Compute asked for (linear part), N.
  const Vec3& force() const noexcept { return force_; }
  void Reset(const Joint7& tau = Joint7::Zero()) noexcept { last_tau_ = tau; }
  const PassiveDsGains& gains() const noexcept { return gains_; }

  /// D(v): the damping matrix aligned with v (λ1·I when |v| is tiny).
  Mat3 Damping(const Vec3& v) const noexcept;

 private:
  PassiveDsGains gains_;
  PandaLimits limits_;
  Joint7 last_tau_ = Joint7::Zero();
  Vec3 force_ = Vec3::Zero();
};

struct ShaperConfig {
  double v_max = 1.7;        ///< m/s
  double a_max = 13.0;       ///< m/s²
  double j_max = 6500.0;     ///< m/s³
  double timeout = 0.05;     ///< s without a command before the watchdog stops the arm
  double w_max = 2.5;        ///< rotation, rad/s
  double dw_max = 25.0;      ///< rotation, rad/s²
  double ddw_max = 12500.0;  ///< rotation, rad/s³
};

class CommandShaper {
 public:
  explicit CommandShaper(const ShaperConfig& config = {});

  /// A new command arrived at time t: linear velocity v (m/s), no rotation (ω = 0).
  void Command(const Vec3& v, double t) noexcept;
  /// A new command arrived at time t: linear v (m/s) and angular w (rad/s, spatial).
  void Command(const Vec3& v, const Vec3& w, double t) noexcept;
  /// The shaped linear velocity for the sample ending at time t (dt long); the
  /// angular one is shaped too, see `angular()`. Real-time safe.
  Vec3 Shape(double t, double dt) noexcept;
  /// The shaped angular velocity of the last Shape, rad/s.
  const Vec3& angular() const noexcept { return w_; }

  bool stopped_by_watchdog() const noexcept { return watchdog_; }
  std::uint64_t watchdog_trips() const noexcept { return trips_; }
  /// Samples where a limit changed the linear or the angular velocity.
  std::uint64_t limited() const noexcept { return limited_; }
  const ShaperConfig& config() const noexcept { return config_; }
  void Reset() noexcept;

 private:
  ShaperConfig config_;
  Vec3 wanted_ = Vec3::Zero(), v_ = Vec3::Zero(), a_ = Vec3::Zero();
  Vec3 wanted_w_ = Vec3::Zero(), w_ = Vec3::Zero(), dw_ = Vec3::Zero();  // angular
  double last_command_ = -1e300;
  bool watchdog_ = false;
  std::uint64_t trips_ = 0, limited_ = 0;
};

}  // namespace rtlplan::control
