#pragma once
/// @file
/// The Franka Emika Panda: kinematics from Franka's modified DH table (Craig's
/// convention, each row ^{i−1}T_i = Rx(α)·Tx(a)·Rz(θ)·Tz(d)), the limits of the
/// Franka documentation, and a tool on the flange (docs/robot.md §1).
///
/// The tool is mounted as the Franka Hand is, rotated −π/4 about the flange z axis,
/// with its tool centre point (the wiping pad's face) `tool_length` along that axis.
/// `Kinematics` gives the TCP pose and the 6×7 geometric Jacobian [J_v; J_ω] in the
/// base frame. Units: m, rad, s, N·m.
/// Allocates: nothing.  Throws: nothing.
#include <array>

#include "rtlplan/core/math.h"

namespace rtlplan::control {

using Joint7 = Vec7;

struct PandaLimits {
  Joint7 q_min, q_max;           ///< rad
  Joint7 dq_max;                 ///< rad/s
  Joint7 ddq_max;                ///< rad/s²
  Joint7 tau_max;                ///< N·m
  double tau_rate_max = 1000.0;  ///< N·m/s (1 N·m per 1 ms sample)
  double v_max = 1.7;            ///< Cartesian translation, m/s
  double a_max = 13.0;           ///< m/s²
  double j_max = 6500.0;         ///< m/s³
  double w_max = 2.5;            ///< rotation, rad/s
};

/// Franka's published limits for the Panda.
PandaLimits PandaDefaultLimits();

/// q = (0, −π/4, 0, −3π/4, 0, π/2, π/4): franka_ros' start pose.
Joint7 PandaReadyPose();

struct PandaPose {
  Vec3 position = Vec3::Zero();  ///< TCP, m
  Mat3 rotation = Mat3::Identity();
  Mat67 jacobian = Mat67::Zero();  ///< rows: linear velocity, angular velocity
  Vec3 flange = Vec3::Zero();      ///< flange origin, m
};

class PandaModel {
 public:
  /// A row of the modified DH table.
  struct DhRow {
    double a, d, alpha;
  };
  static constexpr std::array<DhRow, 7> kDh = {{{0, 0.333, 0},
                                                {0, 0, -1.5707963267948966},
                                                {0, 0.316, 1.5707963267948966},
                                                {0.0825, 0, 1.5707963267948966},
                                                {-0.0825, 0.384, -1.5707963267948966},
                                                {0, 0, 1.5707963267948966},
                                                {0.088, 0, 1.5707963267948966}}};
  static constexpr double kFlangeLength = 0.107;

  explicit PandaModel(double tool_length = 0.1034) : tool_length_(tool_length) {}

  /// TCP pose and Jacobian at q. Real-time safe.
  PandaPose Kinematics(const Joint7& q) const noexcept;
  /// The transform of frame i (1..7) and of the flange (8), for tests and the MJCF.
  Iso3 Frame(const Joint7& q, int i) const noexcept;

  double tool_length() const noexcept { return tool_length_; }
  const PandaLimits& limits() const noexcept { return limits_; }

 private:
  double tool_length_;
  PandaLimits limits_ = PandaDefaultLimits();
};

/// The rotation vector (axis·angle) of R, |angle| ≤ π.
Vec3 RotationVector(const Mat3& r) noexcept;

}  // namespace rtlplan::control
