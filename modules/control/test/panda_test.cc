// Panda kinematics: known poses, the Jacobian against finite differences of the
// forward kinematics, and frames against an independent product of DH matrices.
#include "rtlplan/control/panda.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace rtlplan::control {
namespace {

TEST(Panda, ReadyPoseMatchesTheReference) {
  // docs/robot.md §1: flange (0.307, 0, 0.590), hand TCP (0.307, 0, 0.487) pointing down.
  const PandaModel panda(0.1034);
  const PandaPose p = panda.Kinematics(PandaReadyPose());
  EXPECT_LT((p.flange - Vec3(0.307, 0, 0.590)).norm(), 1.5e-3);
  EXPECT_LT((p.position - Vec3(0.307, 0, 0.487)).norm(), 1.5e-3);
  EXPECT_LT((p.rotation.col(2) - Vec3(0, 0, -1)).norm(), 1e-9);  // tool z straight down
}

TEST(Panda, JacobianMatchesFiniteDifferences) {
  const PandaModel panda(0.12);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  const PandaLimits& l = panda.limits();
  for (int trial = 0; trial < 200; ++trial) {
    Joint7 q;
    for (int i = 0; i < 7; ++i) q[i] = l.q_min[i] + u(rng) * (l.q_max[i] - l.q_min[i]);
    const PandaPose p = panda.Kinematics(q);
    for (int i = 0; i < 7; ++i) {
      const double h = 1e-6;
      Joint7 qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      const PandaPose a = panda.Kinematics(qp), b = panda.Kinematics(qm);
      const Vec3 dv = (a.position - b.position) / (2 * h);
      // Angular: the rotation vector of R(q+h) R(q-h)ᵀ over 2h.
      const Vec3 dw = RotationVector(a.rotation * b.rotation.transpose()) / (2 * h);
      EXPECT_LT((dv - p.jacobian.block<3, 1>(0, i)).norm(), 1e-7) << trial << " " << i;
      EXPECT_LT((dw - p.jacobian.block<3, 1>(3, i)).norm(), 1e-7) << trial << " " << i;
    }
  }
}

TEST(Panda, FramesAreTheProductOfTheDhMatrices) {
  // Independent: the textbook 4×4 matrix of the modified convention, written out.
  auto dh = [](double a, double d, double alpha, double theta) {
    Eigen::Matrix4d t;
    const double ct = std::cos(theta), st = std::sin(theta), ca = std::cos(alpha),
                 sa = std::sin(alpha);
    t << ct, -st, 0, a, st * ca, ct * ca, -sa, -d * sa, st * sa, ct * sa, ca, d * ca, 0, 0, 0, 1;
    return t;
  };
  const PandaModel panda;
  Joint7 q;
  q << 0.3, -0.4, 0.5, -2.0, 0.1, 1.9, -0.6;
  Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
  for (int i = 0; i < 7; ++i) {
    t = t * dh(PandaModel::kDh[i].a, PandaModel::kDh[i].d, PandaModel::kDh[i].alpha, q[i]);
    EXPECT_LT((panda.Frame(q, i + 1).matrix() - t).norm(), 1e-12) << i;
  }
  t = t * dh(0, PandaModel::kFlangeLength, 0, 0);
  EXPECT_LT((panda.Frame(q, 8).matrix() - t).norm(), 1e-12);
  EXPECT_LT((panda.Kinematics(q).flange - t.block<3, 1>(0, 3)).norm(), 1e-12);
}

TEST(Panda, RotationVectorRoundTrips) {
  for (const double angle : {0.0, 0.1, 1.0, 3.0, 3.14}) {
    const Vec3 axis = Vec3(1, -2, 0.5).normalized();
    const Mat3 r = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
    EXPECT_LT((RotationVector(r) - angle * axis).norm(), 1e-9) << angle;
  }
}

}  // namespace
}  // namespace rtlplan::control
