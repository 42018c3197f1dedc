// The passive-DS controller on a plant whose dynamics we know exactly, and the
// output stage's limits and watchdog.
#include "rtlplan/control/controller.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace rtlplan::control
