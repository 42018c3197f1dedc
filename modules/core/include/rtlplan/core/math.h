#pragma once
/// @file
/// Small fixed-size math types shared by every module (Eigen 3.4, SI units).
///
/// Fixed-size Eigen objects live on the stack: no allocation. Quaternions are
/// Eigen's (w, x, y, z), kept unit-norm by their users.

#include <Eigen/Core>
#include <Eigen/Geometry>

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

}  // namespace rtlplan
