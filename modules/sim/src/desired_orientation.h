#pragma once
// The desired orientation R_d both plants track: turned by the commanded spatial
// angular velocity each step. Private to the sim module.
#include <cmath>

#include "rtlplan/core/math.h"

namespace rtlplan::sim::detail {

/// R_d ← Exp(ω dt) R_d: the exact exponential map of the spatial (base-frame) angular
/// velocity ω (rad/s) over dt (s), applied to the unit quaternion r_d and kept unit
/// (no drift). Returns whether R_d moved: a zero or non-finite ω leaves it as it is.
/// Allocates: nothing.
inline bool TurnBy(Quat& r_d, const Vec3& omega, double dt) noexcept {
  const double rate = omega.norm();
  if (!(rate > 0.0) || !std::isfinite(rate * dt)) return false;
  r_d = (Quat(Eigen::AngleAxisd(rate * dt, omega / rate)) * r_d).normalized();
  return true;
}

/// ω_ref as the plants use it: a non-finite command is no rotation.
inline Vec3 FiniteOr0(const Vec3& omega) noexcept {
  return omega.allFinite() ? omega : Vec3::Zero();
}

}  // namespace rtlplan::sim::detail
