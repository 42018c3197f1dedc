#pragma once
// The desired orientation R_d both plants track: turned by the commanded spatial
// angular velocity each step. Private to the sim module.
#include <cmath>

#include "rtlplan/core/math.h"

namespace rtlplan::sim::detail {

/// How far R_d may lead the tool's orientation, rad. A tool that cannot follow (a joint
/// at its limit, a contact) would otherwise let R_d run on, and past π the error's
/// rotation vector flips: the arm would turn the wrong way. In normal tracking the lead
/// is milliradians.
inline constexpr double kMaxLead = 0.25;

/// R_d ← Exp(ω dt) R_d: the exact exponential map of the spatial (base-frame) angular
/// velocity ω (rad/s) over dt (s), applied to the unit quaternion r_d and kept unit
/// (no drift), then kept within kMaxLead of the tool's orientation `r`. Returns whether
/// R_d moved: a zero or non-finite ω leaves it as it is. Allocates: nothing.
inline bool TurnBy(Quat& r_d, const Vec3& omega, double dt, const Mat3& r) noexcept {
  const double rate = omega.norm();
  if (!(rate > 0.0) || !std::isfinite(rate * dt)) return false;
  r_d = (Quat(Eigen::AngleAxisd(rate * dt, omega / rate)) * r_d).normalized();
  const Quat tool(r);
  const Vec3 lead = OrientationError(r_d, tool);
  const double angle = lead.norm();
  if (angle > kMaxLead) r_d = (ExpMap(lead * (kMaxLead / angle)) * tool).normalized();
  return true;
}

/// ω_ref as the plants use it: a non-finite command is no rotation.
inline Vec3 FiniteOr0(const Vec3& omega) noexcept {
  return omega.allFinite() ? omega : Vec3::Zero();
}

}  // namespace rtlplan::sim::detail
