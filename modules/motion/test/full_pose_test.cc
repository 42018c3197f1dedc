// The motion planner on SE(3): the orientation CLF of a full-pose motion, reach tasks with
// an orientation, position-only behaviours holding the tool's orientation, and the blend.
// The plant is an ideal integrator of (ẋ_ref, ω_ref): x += ẋ dt, q ← Exp(ω dt) ⊗ q.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "rtlplan/motion/motion_planner.h"

namespace rtlplan::motion {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDt = 1e-3;

// A stir: a 6 cm circle in 3 s while the tool, pointing down, tilts by up to 0.6 rad.
ds::FourierCurve Stir(double period = 3.0) {
  std::vector<double> phases;
  std::vector<Vec3> points;
  std::vector<Quat> quats;
  for (int i = 0; i < 200; ++i) {
    const double phi = 2 * kPi * i / 200;
    phases.push_back(phi);
    points.emplace_back(0.5 + 0.06 * std::cos(phi), 0.06 * std::sin(phi), 0.25);
    quats.push_back(Quat(0, 1, 0, 0) *
                    ExpMap(Vec3(0.6 * std::sin(phi), 0.3 * std::cos(2 * phi), 0)));
  }
  ds::FourierCurve::Options o;
  o.harmonics = 4;
  const ds::FourierCurve fit = ds::FourierCurve::FitPhased(phases, points, period, o);
  return ds::FourierCurve(fit.cosine_coefficients(), fit.sine_coefficients(), period, o,
                          ds::FourierCurve::FitOrientation(phases, quats, 4, 5.0));
}

void Integrate(Vec3& x, Quat& q, const MotionOutput& out) {
  x += kDt * out.x_ref_dot;
  q = (ExpMap(kDt * out.omega_ref) * q).normalized();
}

TEST(FullPose, ConvergesOntoATurningLoopAtTheCLFRate) {
  const ds::FourierCurve stir = Stir();
  MotionConfig c;
  c.max_angular_speed = 20.0;  // no saturation: the CLF's rate is what shows
  MotionPlanner p(c);
  p.SetNominal(&stir, 0.0);
  Vec3 x = stir.Position(0.0) + Vec3(0.02, -0.01, 0.01);
  Quat q = ExpMap(Vec3(0.5, -0.5, 0.3)) * stir.reference().orientation[0];
  MotionOutput out;
  p.Step(x, q, 0.0, out);
  const double e0 = out.orientation_error;
  ASSERT_GT(e0, 0.7);
  double worst_late = 0;
  for (int k = 1; k < 6000; ++k) {
    Integrate(x, q, out);
    p.Step(x, q, k * kDt, out);
    // The error against the target sample decays at least at α_R/2 (V_R at α_R), up
    // to the target's own step from one reference sample to the next.
    const double bound = e0 * std::exp(-0.5 * c.orientation_alpha * k * kDt) + 0.02;
    ASSERT_LE(out.orientation_error, bound) << "t = " << k * kDt;
    if (k > 3000) {
      // Against the continuous curve at the position's phase (the target is its sample).
      Quat qd;
      Vec3 wd;
      stir.Orientation(stir.ClosestPhase(x), qd, wd);
      worst_late = std::max(worst_late, OrientationError(qd, q).norm());
    }
  }
  // Settled on the loop: the orientation follows it within 0.01 rad while it turns.
  EXPECT_LT(worst_late, 0.01);
  EXPECT_LT(std::sqrt(out.lyapunov), 0.003);
  EXPECT_TRUE(out.target_orientation.coeffs().allFinite());
}

TEST(FullPose, AngularSpeedStaysWithinItsLimit) {
  const ds::FourierCurve stir = Stir(12.0);  // turning at up to 0.45 rad/s
  MotionConfig c;
  c.max_angular_speed = 0.8;
  MotionPlanner p(c);
  p.SetNominal(&stir, 0.0);
  Vec3 x = stir.Position(0.0);
  Quat q = ExpMap(Vec3(0, 0, 2.5)) * stir.reference().orientation[0];  // 2.5 rad off
  MotionOutput out;
  double peak = 0;
  for (int k = 0; k < 8000; ++k) {
    p.Step(x, q, k * kDt, out);
    peak = std::max(peak, out.omega_ref.cwiseAbs().maxCoeff());
    Integrate(x, q, out);
  }
  EXPECT_LE(peak, 0.8 + 1e-9);
  EXPECT_GT(peak, 0.79);  // it did saturate
  EXPECT_LT(out.orientation_error, 0.01);
}

TEST(FullPose, ReachMeetsPositionAndOrientationByTheDeadline) {
  MotionConfig c;
  MotionPlanner p(c);
  Vec3 x(0.4, -0.1, 0.3);
  Quat q(0, 1, 0, 0);
  ReachTask task;
  task.target = Vec3(0.55, 0.1, 0.25);
  task.epsilon = 0.02;
  task.deadline = 2.0;
  task.orient = true;
  task.orientation = ExpMap(Vec3(0.0, 0.9, 0.3)) * q;  // ~0.95 rad away
  task.angle_tolerance = 0.05;
  p.SetReach(task, x, q, 0.0);
  MotionOutput out;
  double reached_at = -1, position_at = -1, min_barrier = 1e9;
  for (int k = 0; k < 3000; ++k) {
    const double t = k * kDt;
    p.Step(x, q, t, out);
    // The tube holds until the reach is met (then the tool settles within θ_ε, inside
    // what the tube's end θ' = tightening·θ_ε would allow or not: it is done).
    if (reached_at < 0 && !out.reached)
      min_barrier = std::min(min_barrier, out.orientation_barrier);
    const bool at_position = (x - task.target).norm() <= task.epsilon;
    if (at_position && position_at < 0) position_at = t;
    const bool both = at_position && OrientationError(task.orientation, q).norm() <= 0.05;
    EXPECT_EQ(out.reached, both) << "t = " << t;
    if (out.reached && reached_at < 0) reached_at = t;
    Integrate(x, q, out);
  }
  EXPECT_GE(reached_at, 0.0);
  EXPECT_LE(reached_at, task.deadline);
  EXPECT_GE(min_barrier, -1e-6);  // the orientation's tube held until the reach was met
  EXPECT_LT(OrientationError(task.orientation, q).norm(), 0.05);
}

TEST(FullPose, APositionOnlyBehaviourHoldsTheOrientationItStartedWith) {
  std::vector<Vec3> pts;
  for (int i = 0; i < 100; ++i) {
    const double phi = 2 * kPi * i / 100;
    pts.emplace_back(0.5 + 0.1 * std::cos(phi), 0.1 * std::sin(phi), 0.3);
  }
  const ds::FourierCurve wipe = ds::FourierCurve::Fit(pts, 5.0, {.harmonics = 4});
  ASSERT_FALSE(wipe.full_pose());
  MotionPlanner p(MotionConfig{});
  p.SetNominal(&wipe, 0.0);
  const Quat start = ExpMap(Vec3(0.2, 2.8, 0.1));
  Vec3 x = wipe.Position(0.0);
  Quat q = start;
  MotionOutput out;
  for (int k = 0; k < 1000; ++k) {
    p.Step(x, q, k * kDt, out);
    EXPECT_LT(out.omega_ref.norm(), 1e-12);  // at the held orientation: nothing to do
    Integrate(x, q, out);
  }
  // A push turns the tool by 0.3 rad: it turns back to where it started.
  q = ExpMap(Vec3(0.3, 0, 0)) * q;
  for (int k = 1000; k < 3000; ++k) {
    p.Step(x, q, k * kDt, out);
    Integrate(x, q, out);
  }
  EXPECT_LT(OrientationError(start, q).norm(), 1e-3);
  // The position-only Step keeps ω = 0.
  p.Step(x, 3.0, out);
  EXPECT_LT(out.omega_ref.norm(), 1e-12);
}

TEST(FullPose, ASwitchBlendsTheAngularVelocity) {
  const ds::FourierCurve stir = Stir();
  MotionConfig c;
  MotionPlanner p(c);
  p.SetNominal(&stir, 0.0);
  Vec3 x = stir.Position(0.0);
  Quat q = stir.reference().orientation[0];
  MotionOutput out;
  for (int k = 0; k < 1500; ++k) {
    p.Step(x, q, k * kDt, out);
    Integrate(x, q, out);
  }
  const Vec3 before = out.omega_ref;
  ASSERT_GT(before.norm(), 0.2);  // turning
  p.SetHold(1.5);
  const Quat at_switch = q;
  double largest_jump = 0, farthest = 0, turned_back = 0;
  Vec3 last = before;
  for (int k = 1500; k < 1500 + 2000; ++k) {
    p.Step(x, q, k * kDt, out);
    largest_jump = std::max(largest_jump, (out.omega_ref - last).norm());
    last = out.omega_ref;
    Integrate(x, q, out);
    // The tool turns on while the blend fades ω out, then holds where it came to: it
    // never turns back towards where it was at the switch.
    const double away = OrientationError(q, at_switch).norm();
    farthest = std::max(farthest, away);
    turned_back = std::max(turned_back, farthest - away);
  }
  // Over Δt = 0.67 s the command goes from ~before to 0 in steps of ~|before|·dt/Δt.
  EXPECT_LT(largest_jump, 5.0 * before.norm() * kDt / c.mixing_duration + 1e-6);
  EXPECT_LT(out.omega_ref.norm(), 1e-3);  // holding
  EXPECT_GT(farthest, 0.05);              // it turned on during the blend
  EXPECT_LT(turned_back, 1e-3);           // and held there
}

// A reach with an orientation and no deadline gets the time to turn: t* covers the angle
// at ω_u as well as the distance at v_u (1 cm away but 1.2 rad off: 2.4 s, not 0.05 s).
TEST(FullPose, AReachCloseByButTurnedFarGetsTheTimeToTurn) {
  MotionPlanner p(MotionConfig{});
  Vec3 x(0.5, 0.0, 0.3);
  Quat q(0, 1, 0, 0);
  ReachTask task;
  task.target = x + Vec3(0.01, 0, 0);
  task.epsilon = 0.005;
  task.speed = 0.2;
  task.orient = true;
  task.orientation = ExpMap(Vec3(0, 1.2, 0)) * q;
  task.angle_tolerance = 0.05;
  p.SetReach(task, x, q, 0.0);
  EXPECT_NEAR(p.reach_deadline(), 1.2 / task.angular_speed, 1e-9);
  MotionOutput out;
  double reached_at = -1, min_barrier = 1e9;
  for (int k = 0; k < 4000 && reached_at < 0; ++k) {
    p.Step(x, q, k * kDt, out);
    min_barrier = std::min(min_barrier, out.orientation_barrier);
    if (out.reached) reached_at = k * kDt;
    Integrate(x, q, out);
  }
  EXPECT_GE(reached_at, 0.0);
  EXPECT_LE(reached_at, p.reach_deadline());
  EXPECT_GE(min_barrier, -1e-6);
  EXPECT_EQ(p.counters().relaxed, 0u);
}

}  // namespace
}  // namespace rtlplan::motion
