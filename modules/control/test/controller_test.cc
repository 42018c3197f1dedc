// The passive-DS controller on a plant whose dynamics we know exactly, and the
// output stage's limits and watchdog.
#include "rtlplan/control/controller.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace rtlplan::control {
namespace {

// A 7-joint plant with M = diag(m), no bias, and a fixed full-rank Jacobian: the
// closed loop is q̈ = M⁻¹ τ, ẋ = J q̇.
struct LinearPlant {
  Mat7 mass = Mat7::Identity();
  Mat67 jacobian;
  Joint7 q = Joint7::Zero(), dq = Joint7::Zero();
  LinearPlant() {
    std::mt19937_64 rng(4);
    std::normal_distribution<double> n(0, 1);
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 7; ++c) jacobian(r, c) = (r == c ? 1.0 : 0.0) + 0.2 * n(rng);
    for (int i = 0; i < 7; ++i) mass(i, i) = 0.5 + 0.3 * i;
  }
  void Step(const Joint7& tau, double dt) {
    dq += dt * mass.inverse() * tau;
    q += dt * dq;
  }
};

TEST(PassiveDsController, TracksTheDesiredVelocityAndHoldsOrientation) {
  LinearPlant plant;
  PassiveDsController c;
  PassiveDsController::Input in;
  in.jacobian = plant.jacobian;
  in.mass = plant.mass;
  in.v_desired = Vec3(0.1, -0.05, 0.0);
  for (int k = 0; k < 3000; ++k) {
    in.q = plant.q;
    in.dq = plant.dq;
    plant.Step(c.Compute(in, 1e-3), 1e-3);
  }
  const Vec6 twist = plant.jacobian * plant.dq;
  EXPECT_LT((twist.head<3>() - in.v_desired).norm(), 1e-3);
  EXPECT_LT(twist.tail<3>().norm(), 1e-3);
}

TEST(PassiveDsController, DampingIsAlignedWithTheDesiredVelocity) {
  PassiveDsController c({.lambda0 = 200, .lambda1 = 50});
  const Vec3 v(0.0, 0.3, 0.0);
  const Mat3 d = c.Damping(v);
  EXPECT_LT((d * v - 200 * v).norm(), 1e-12);                         // along v: λ0
  EXPECT_LT((d * Vec3::UnitX() - 50 * Vec3::UnitX()).norm(), 1e-12);  // across: λ1
  EXPECT_LT((c.Damping(Vec3::Zero()) - 50 * Mat3::Identity()).norm(), 1e-12);
}

TEST(PassiveDsController, NullSpaceTorqueDoesNotAccelerateTheTask) {
  LinearPlant plant;
  PassiveDsController with({.ns_stiffness = 5.0}),
      without({.ns_stiffness = 0.0, .ns_damping = 0.0});
  PassiveDsController::Input in;
  in.jacobian = plant.jacobian;
  in.mass = plant.mass;
  in.q << 0.5, -0.3, 0.2, 0.1, -0.4, 0.3, 0.2;
  in.q_nullspace = Joint7::Zero();
  // No rate limit in the way: a long sample.
  const Joint7 a = with.Compute(in, 1.0), b = without.Compute(in, 1.0);
  EXPECT_GT((a - b).norm(), 0.1);  // the posture term is there
  // ... but produces no task-space acceleration: J M⁻¹ (τ_a − τ_b) = 0.
  EXPECT_LT((plant.jacobian * plant.mass.inverse() * (a - b)).norm(), 1e-9);
}

TEST(PassiveDsController, AngularVelocityReferenceIsMetByTheRotationalDamping) {
  LinearPlant plant;
  PassiveDsGains gains;
  PassiveDsController c(gains);
  PassiveDsController::Input in;
  in.jacobian = plant.jacobian;
  in.mass = plant.mass;
  in.w_desired = Vec3(0.3, -0.2, 0.5);  // R = R_d, ω = 0, at the posture, no bias
  // No rate limit in the way: a long sample. τ = Jᵀ W, so W = (J Jᵀ)⁻¹ J τ.
  const Joint7 tau = c.Compute(in, 1.0);
  const Mat6 jjt = plant.jacobian * plant.jacobian.transpose();
  const Vec6 wrench = jjt.ldlt().solve(plant.jacobian * tau);
  EXPECT_LT(wrench.head<3>().norm(), 1e-12);
  EXPECT_LT((wrench.tail<3>() - gains.rot_damping * in.w_desired).norm(), 1e-12);
  // ω_d = 0: the law of before, nothing to do at rest.
  in.w_desired.setZero();
  c.Reset();
  EXPECT_LT(c.Compute(in, 1.0).norm(), 1e-12);
}

TEST(PassiveDsController, TorqueRateAndMagnitudeAreLimited) {
  LinearPlant plant;
  PassiveDsController c;
  PassiveDsController::Input in;
  in.jacobian = plant.jacobian;
  in.mass = plant.mass;
  in.v_desired = Vec3(5.0, 0, 0);  // absurd: saturates
  Joint7 last = Joint7::Zero();
  const Joint7 limit = PandaDefaultLimits().tau_max;
  for (int k = 0; k < 200; ++k) {
    const Joint7 tau = c.Compute(in, 1e-3);
    EXPECT_LE((tau - last).cwiseAbs().maxCoeff(), 1.0 + 1e-12);
    EXPECT_LE((tau.cwiseAbs() - limit).maxCoeff(), 1e-12);
    last = tau;
  }
  EXPECT_GE(last.cwiseAbs().maxCoeff(), 11.9);  // reached a limit
}

TEST(CommandShaper, KeepsVelocityAccelerationAndJerkWithinLimits) {
  CommandShaper s({.v_max = 1.0, .a_max = 5.0, .j_max = 500.0, .timeout = 0.05});
  const double dt = 1e-3;
  Vec3 v_prev = Vec3::Zero(), a_prev = Vec3::Zero();
  double worst_jerk = 0;
  for (int k = 0; k < 2000; ++k) {
    const double t = k * dt;
    s.Command(k < 1000 ? Vec3(3.0, 0, 0) : Vec3(0, 0.5, 0), t);  // steps, one beyond v_max
    const Vec3 v = s.Shape(t, dt);
    const Vec3 a = (v - v_prev) / dt;
    EXPECT_LE(v.norm(), 1.0 + 1e-12);
    EXPECT_LE(a.norm(), 5.0 + 1e-9) << k;
    worst_jerk = std::max(worst_jerk, ((a - a_prev) / dt).norm());
    v_prev = v;
    a_prev = a;
  }
  EXPECT_LE(worst_jerk, 500.0 * 1.2);  // the sample that lands on the target: within 20 %
  EXPECT_LT((v_prev - Vec3(0, 0.5, 0)).norm(), 1e-9);  // settled on the last command
  EXPECT_FALSE(s.stopped_by_watchdog());
}

TEST(CommandShaper, KeepsAngularVelocityAccelerationAndJerkWithinLimits) {
  CommandShaper s;  // Franka's rotational limits: 2.5 rad/s, 25 rad/s², 12500 rad/s³
  const double dt = 1e-3;
  Vec3 w_prev = Vec3::Zero(), a_prev = Vec3::Zero();
  double worst_jerk = 0, peak = 0;
  for (int k = 0; k < 2000; ++k) {
    const double t = k * dt;
    s.Command(Vec3::Zero(), k < 1000 ? Vec3(5.0, 0, 0) : Vec3(0, 0, -1.0), t);  // 5 > w_max
    EXPECT_LT(s.Shape(t, dt).norm(), 1e-12);                                    // no linear motion
    const Vec3 w = s.angular();
    const Vec3 a = (w - w_prev) / dt;
    EXPECT_LE(w.norm(), 2.5 + 1e-12);
    EXPECT_LE(a.norm(), 25.0 + 1e-9) << k;
    worst_jerk = std::max(worst_jerk, ((a - a_prev) / dt).norm());
    peak = std::max(peak, w.norm());
    w_prev = w;
    a_prev = a;
  }
  EXPECT_NEAR(peak, 2.5, 1e-9);                         // the step was cut to w_max
  EXPECT_LE(worst_jerk, 12500.0 * 1.2);                 // within 20 %, as the linear one
  EXPECT_LT((w_prev - Vec3(0, 0, -1.0)).norm(), 1e-9);  // settled on the last command
  EXPECT_GT(s.limited(), 0u);
  EXPECT_FALSE(s.stopped_by_watchdog());
}

TEST(CommandShaper, LinearShapingIsUnchangedByAZeroAngularCommand) {
  CommandShaper a({.v_max = 1.0, .a_max = 5.0, .j_max = 500.0, .timeout = 0.05}), b(a.config());
  const double dt = 1e-3;
  for (int k = 0; k < 1500; ++k) {
    const Vec3 v = k < 700 ? Vec3(3.0, -1.0, 0.5) : Vec3(0, 0.5, 0);
    a.Command(v, k * dt);
    b.Command(v, Vec3::Zero(), k * dt);
    ASSERT_EQ(a.Shape(k * dt, dt), b.Shape(k * dt, dt)) << k;  // bit for bit
    ASSERT_EQ(b.angular(), Vec3::Zero());
  }
  EXPECT_EQ(a.limited(), b.limited());
  // Non-finite commands are zero, as for v.
  b.Command(Vec3::Zero(), Vec3(std::nan(""), 0, 0), 1.5);
  b.Shape(1.5, dt);
  EXPECT_TRUE(b.angular().allFinite());
}

TEST(CommandShaper, WatchdogStopsTheArmWhenCommandsStop) {
  CommandShaper s({.v_max = 1.7, .a_max = 13.0, .j_max = 6500.0, .timeout = 0.02});
  const double dt = 1e-3;
  for (int k = 0; k < 300; ++k) {
    if (k < 100) s.Command(Vec3(0.2, 0, 0), k * dt);  // then silence
    const Vec3 v = s.Shape(k * dt, dt);
    if (k == 99 || k == 115) {  // still going within the timeout
      EXPECT_NEAR(v.x(), 0.2, 1e-9);
    }
  }
  EXPECT_TRUE(s.stopped_by_watchdog());
  EXPECT_EQ(s.watchdog_trips(), 1u);
  EXPECT_LT(s.Shape(0.3, dt).norm(), 1e-12);  // at rest
  s.Command(Vec3(0.1, 0, 0), 0.301);
  s.Shape(0.301, dt);
  EXPECT_FALSE(s.stopped_by_watchdog());
}

TEST(CommandShaper, WatchdogStopsTheRotationToo) {
  CommandShaper s({.timeout = 0.02});
  const double dt = 1e-3;
  double w_prev = 0;
  for (int k = 0; k < 400; ++k) {
    if (k < 200) s.Command(Vec3(0.2, 0, 0), Vec3(0, 1.0, 0), k * dt);  // then silence
    s.Shape(k * dt, dt);
    const double w = s.angular().norm();
    if (k == 199 || k == 215) {
      EXPECT_NEAR(w, 1.0, 1e-9);  // still turning within the timeout
    }
    if (k > 221) {
      EXPECT_LE(w, w_prev + 1e-12) << k;  // slowing down, within the angular limits
    }
    EXPECT_LE(std::abs(w - w_prev) / dt, 25.0 + 1e-9) << k;
    w_prev = w;
  }
  EXPECT_TRUE(s.stopped_by_watchdog());
  EXPECT_EQ(s.watchdog_trips(), 1u);
  s.Shape(0.4, dt);
  EXPECT_LT(s.angular().norm(), 1e-12);  // at rest
}

}  // namespace
}  // namespace rtlplan::control
