#pragma once
/// @file
/// Small fixed-size math types shared by every module (Eigen 3.4, SI units).
///
/// Fixed-size Eigen objects live on the stack: no allocation. Quaternions are
/// Eigen's (w, x, y, z), kept unit-norm by their users.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace rtlplan {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Vec7 = Eigen::Matrix<double, 7, 1>;
using Mat3 = Eigen::Matrix3d;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Mat67 = Eigen::Matrix<double, 6, 7>;
using Mat7 = Eigen::Matrix<double, 7, 7>;
using Quat = Eigen::Quaterniond;
using Iso3 = Eigen::Isometry3d;

/// Clamps every component of `v` to [-limit, limit].
template <class Derived>
auto ClampAbs(const Eigen::MatrixBase<Derived>& v, double limit) {
  return v.cwiseMax(-limit).cwiseMin(limit);
}

/// Scales `v` down so that its Euclidean norm is at most `max_norm` (>= 0).
template <class Derived>
typename Derived::PlainObject ClampNorm(const Eigen::MatrixBase<Derived>& v, double max_norm) {
  const double n = v.norm();
  if (n > max_norm && n > 0.0) return v * (max_norm / n);
  return v;
}

/// The log map of a unit quaternion: its rotation vector (axis times angle), of the
/// shorter of the two rotations q and −q stand for, so |angle| <= π.
inline Vec3 LogMap(const Quat& q) noexcept {
  Vec3 v = q.vec();
  double w = q.w();
  if (w < 0.0) {
    v = -v;
    w = -w;
  }
  const double s = v.norm();
  if (s < 1e-9) return 2.0 * v / std::max(w, 1e-9);  // angle ≈ 2s/w near the identity
  return v * (2.0 * std::atan2(s, w) / s);
}

/// The exponential map: the unit quaternion of rotation vector r (rad).
inline Quat ExpMap(const Vec3& r) noexcept {
  const double angle = r.norm();
  // sin(θ/2)/θ, by its series near 0.
  const double k = angle < 1e-6 ? 0.5 - angle * angle / 48.0 : std::sin(0.5 * angle) / angle;
  return Quat(std::cos(0.5 * angle), k * r.x(), k * r.y(), k * r.z());
}

/// The orientation error of q with respect to a target, as a rotation vector in the
/// base frame: LogMap(target ⊗ q⁻¹), the rotation that takes q to the target (rad).
/// For a target moving at ω* and q at ω (both spatial), d‖e‖²/dt = 2 eᵀ(ω* − ω).
inline Vec3 OrientationError(const Quat& target, const Quat& q) noexcept {
  return LogMap(target * q.conjugate());
}

/// q or −q, whichever lies in the hemisphere of `near` (q·near >= 0).
inline Quat SameHemisphere(const Quat& q, const Quat& near) noexcept {
  return q.coeffs().dot(near.coeffs()) < 0.0 ? Quat(-q.coeffs()) : q;
}

}  // namespace rtlplan
