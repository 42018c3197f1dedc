#include "rtlplan/control/panda.h"

#include <cmath>
#include <numbers>

namespace rtlplan::control {

PandaLimits PandaDefaultLimits() {
  PandaLimits l;
  l.q_min << -2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973;
  l.q_max << 2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973;
  l.dq_max << 2.1750, 2.1750, 2.1750, 2.1750, 2.6100, 2.6100, 2.6100;
  l.ddq_max << 15, 7.5, 10, 12.5, 15, 20, 20;
  l.tau_max << 87, 87, 87, 87, 12, 12, 12;
  return l;
}

Joint7 PandaReadyPose() {
  constexpr double pi = std::numbers::pi;
  Joint7 q;
  q << 0, -pi / 4, 0, -3 * pi / 4, 0, pi / 2, pi / 4;
  return q;
}

namespace {

// Rx(α)·Tx(a)·Rz(θ)·Tz(d).
Iso3 DhTransform(double a, double d, double alpha, double theta) {
  Iso3 t = Iso3::Identity();
  t.rotate(Eigen::AngleAxisd(alpha, Vec3::UnitX()));
  t.translate(Vec3(a, 0, 0));
  t.rotate(Eigen::AngleAxisd(theta, Vec3::UnitZ()));
  t.translate(Vec3(0, 0, d));
  return t;
}

}  // namespace

Iso3 PandaModel::Frame(const Joint7& q, int i) const noexcept {
  Iso3 t = Iso3::Identity();
  for (int k = 0; k < std::min(i, 7); ++k)
    t = t * DhTransform(kDh[k].a, kDh[k].d, kDh[k].alpha, q[k]);
  if (i >= 8) t = t * DhTransform(0, kFlangeLength, 0, 0);
  return t;
}

PandaPose PandaModel::Kinematics(const Joint7& q) const noexcept {
  // Joint axes z_i and origins o_i along the chain: R ← R·Rx(α)·Rz(θ),
  // p ← p + R·Rx(α)·(a, 0, 0) + d·z_i (the constant Rx(α) parts precomputed).
  struct Fixed {
    Mat3 rx[7];
  };
  static const Fixed fixed = [] {
    Fixed f;
    for (int k = 0; k < 7; ++k)
      f.rx[k] = Eigen::AngleAxisd(kDh[k].alpha, Vec3::UnitX()).toRotationMatrix();
    return f;
  }();
  std::array<Vec3, 7> axis, origin;
  Mat3 r = Mat3::Identity();
  Vec3 p = Vec3::Zero();
  for (int k = 0; k < 7; ++k) {
    const Mat3 ra = r * fixed.rx[k];
    p += ra.col(0) * kDh[k].a;
    const double c = std::cos(q[k]), s = std::sin(q[k]);
    Mat3 rz;
    rz << c, -s, 0, s, c, 0, 0, 0, 1;
    r = ra * rz;
    axis[k] = r.col(2);
    origin[k] = p;
    p += kDh[k].d * axis[k];
  }
  PandaPose pose;
  pose.flange = p + kFlangeLength * r.col(2);
  // The tool: −π/4 about the flange z, TCP tool_length along it.
  const double c = std::cos(-std::numbers::pi / 4), s = std::sin(-std::numbers::pi / 4);
  Mat3 tool;
  tool << c, -s, 0, s, c, 0, 0, 0, 1;
  pose.rotation = r * tool;
  pose.position = pose.flange + tool_length_ * r.col(2);
  for (int k = 0; k < 7; ++k) {
    pose.jacobian.block<3, 1>(0, k) = axis[k].cross(pose.position - origin[k]);
    pose.jacobian.block<3, 1>(3, k) = axis[k];
  }
  return pose;
}

Vec3 RotationVector(const Mat3& r) noexcept {
  const Eigen::AngleAxisd aa(r);
  double angle = aa.angle();
  Vec3 axis = aa.axis();
  if (angle > std::numbers::pi) {
    angle = 2 * std::numbers::pi - angle;
    axis = -axis;
  }
  return axis * angle;
}

}  // namespace rtlplan::control
