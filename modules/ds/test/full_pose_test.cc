// Full-pose nominal motions: the SO(3) maps, the orientation part of a Fourier loop and
// of a stroke, the 7 → 6 learned field and their model files.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <random>

#include "ds_test_util.h"
#include "rtlplan/ds/motion_model.h"
#include "rtlplan/ds/nominal_motion.h"

namespace rtlplan::ds {
namespace {

constexpr double kPi = std::numbers::pi;

double Angle(const Quat& a, const Quat& b) { return OrientationError(a, b).norm(); }

// A turning loop shaped like a stir: a circle of 6 cm while the tool, pointing down
// (q ≈ (0, 1, 0, 0), where w crosses zero), tilts by up to 0.6 rad.
Vec3 LoopPosition(double phi) {
  return Vec3(0.5 + 0.06 * std::cos(phi), 0.06 * std::sin(phi), 0.25 + 0.01 * std::sin(2 * phi));
}
Quat LoopOrientation(double phi) {
  const Quat down(0.0, 1.0, 0.0, 0.0);
  return down * ExpMap(Vec3(0.6 * std::sin(phi), 0.3 * std::cos(2 * phi), 0.2 * std::cos(phi)));
}

TEST(SO3, LogAndExpAreInverseUpToPi) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 500; ++i) {
    Vec3 r(u(rng), u(rng), u(rng));
    r *= (0.999 * kPi) * std::abs(u(rng)) / std::max(1e-12, r.norm());
    const Quat q = ExpMap(r);
    EXPECT_NEAR(q.norm(), 1.0, 1e-12);
    EXPECT_LT((LogMap(q) - r).norm(), 1e-9) << r.transpose();
    EXPECT_LT((LogMap(Quat(-q.coeffs())) - r).norm(), 1e-9) << "the sign of q is irrelevant";
    // Eigen's angle-axis agrees.
    const Eigen::AngleAxisd aa(q);
    EXPECT_LT((aa.angle() * aa.axis() - r).norm(), 1e-9);
  }
  EXPECT_LT(LogMap(ExpMap(Vec3(1e-12, 0, 0))).norm(), 2e-12);
}

// The identity the orientation CLF and CBF rest on: for e = Log(q* ⊗ q⁻¹) with q* turning
// at ω* and q at ω (base frame), d‖e‖²/dt = 2 eᵀ(ω* − ω), up to angles near π.
TEST(SO3, ErrorRateIsTwoETimesTheAngularVelocityDifference) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double h = 1e-6;
  for (int i = 0; i < 300; ++i) {
    const Quat q = ExpMap(Vec3(u(rng), u(rng), u(rng)) * 1.5);
    const Quat target = ExpMap(Vec3(u(rng), u(rng), u(rng)) * 1.7);
    if (OrientationError(target, q).norm() > 2.8) continue;
    const Vec3 w(u(rng), u(rng), u(rng)), w_target(u(rng), u(rng), u(rng));
    auto v = [&](double t) {
      return OrientationError(ExpMap(t * w_target) * target, ExpMap(t * w) * q).squaredNorm();
    };
    const double fd = (v(h) - v(-h)) / (2 * h);
    const Vec3 e = OrientationError(target, q);
    EXPECT_NEAR(fd, 2.0 * e.dot(w_target - w), 1e-6) << i;
  }
}

TEST(SO3, RightJacobianGivesTheBodyAngularVelocity) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double h = 1e-6;
  for (int i = 0; i < 200; ++i) {
    const Vec3 r = Vec3(u(rng), u(rng), u(rng)) * (i < 20 ? 1e-5 : 1.4);
    const Vec3 rd(u(rng), u(rng), u(rng));
    // Body angular velocity of Exp(r(t)): Log(Exp(r)⁻¹ ⊗ Exp(r + h ṙ)) / h.
    const Vec3 fd = LogMap(ExpMap(r - h * rd).conjugate() * ExpMap(r + h * rd)) / (2 * h);
    EXPECT_LT((RightJacobian(r) * rd - fd).norm(), 1e-6) << i;
  }
}

TEST(FullPoseFourier, FitsATurningLoopWhoseQuaternionsCrossWZero) {
  const int n = 200;
  std::vector<double> phases;
  std::vector<Vec3> points;
  std::vector<Quat> quats;
  double w_lo = 1, w_hi = -1;
  Quat previous = LoopOrientation(0);
  for (int i = 0; i < n; ++i) {
    const double phi = 2 * kPi * i / n;
    phases.push_back(phi);
    points.push_back(LoopPosition(phi));
    Quat q = SameHemisphere(LoopOrientation(phi), previous);
    previous = q;
    // Every other sample flipped: the fit must not care about the samples' signs.
    quats.push_back(i % 2 == 0 ? q : Quat(-q.coeffs()));
    w_lo = std::min(w_lo, q.w());
    w_hi = std::max(w_hi, q.w());
  }
  ASSERT_LT(w_lo, 0.0);
  ASSERT_GT(w_hi, 0.0);
  FourierCurve::Options o;
  o.harmonics = 4;
  CurveOrientation orientation = FourierCurve::FitOrientation(phases, quats, 4, 5.0);
  const FourierCurve c = FourierCurve(
      FourierCurve::FitPhased(phases, points, 3.0, o).cosine_coefficients(),
      FourierCurve::FitPhased(phases, points, 3.0, o).sine_coefficients(), 3.0, o, orientation);
  ASSERT_TRUE(c.full_pose());
  const Reference& ref = c.reference();
  ASSERT_EQ(ref.orientation.size(), ref.position.size());
  double worst = 0, worst_w = 0;
  const double omega = 2 * kPi / 3.0, h = 1e-5;
  for (std::size_t i = 0; i < ref.position.size(); ++i) {
    const double phi = 2 * kPi * static_cast<double>(i) / static_cast<double>(ref.position.size());
    worst = std::max(worst, Angle(ref.orientation[i], LoopOrientation(phi)));
    if (i > 0) {
      EXPECT_GE(ref.orientation[i].coeffs().dot(ref.orientation[i - 1].coeffs()), 0.0);
    }
    // ω* against the true loop's, by central differences in time.
    const Vec3 w_true =
        OrientationError(LoopOrientation(phi + h), LoopOrientation(phi - h)) / (2 * h / omega);
    worst_w = std::max(worst_w, (ref.angular_velocity[i] - w_true).norm());
  }
  EXPECT_LT(worst, 1e-3);    // rad
  EXPECT_LT(worst_w, 5e-3);  // rad/s, of a peak near 1.5
  // On the curve with its orientation, the field's ω is the curve's; off it, the pull
  // brings the orientation back: ω − ω* = k_R e, so d‖e‖²/dt = −2 k_R ‖e‖².
  const double phi = 1.1;
  Quat qd;
  Vec3 wd;
  c.Orientation(phi, qd, wd);
  Vec3 v, w;
  c.Twist(c.Position(phi), qd, v, w);
  EXPECT_LT((w - omega * wd).norm(), 1e-6);
  const Quat off = ExpMap(Vec3(0.0, 0.0, 0.4)) * qd;
  c.Twist(c.Position(phi), off, v, w);
  const Vec3 e = OrientationError(qd, off);
  EXPECT_NEAR(e.norm(), 0.4, 1e-9);
  EXPECT_LT((w - omega * wd - 5.0 * e).norm(), 1e-6);
  // Position: Twist's v is Velocity's.
  EXPECT_LT((v - c.Velocity(c.Position(phi))).norm(), 1e-12);
}

TEST(FullPoseFourier, RefusesALoopThatTurnsTooFarFromItsMean) {
  std::vector<double> phases;
  std::vector<Quat> quats;
  for (int i = 0; i < 50; ++i) {
    phases.push_back(2 * kPi * i / 50);
    quats.push_back(ExpMap(Vec3(0, 0, 2 * kPi * i / 50)));  // a whole turn about z
  }
  EXPECT_THROW(FourierCurve::FitOrientation(phases, quats, 3, 5.0), std::invalid_argument);
}

TEST(FullPoseStroke, FollowsItsOrientationAndRestsAtTheEnd) {
  std::vector<Vec3> points;
  std::vector<Quat> quats;
  const int n = 200;
  for (int i = 0; i < n; ++i) {
    const double s = static_cast<double>(i) / (n - 1);
    points.emplace_back(0.45 + 0.1 * s, -0.2 + 0.3 * s, 0.3 - 0.1 * std::sin(kPi * s));
    // A scoop: the tool turns by 1.2 rad about y as it goes, from tool-down.
    quats.push_back(Quat(0, 1, 0, 0) * ExpMap(Vec3(0, 1.2 * s, 0)));
  }
  const StrokeMotion stroke(points, quats, 4.0, 20.0, 5.0);
  ASSERT_TRUE(stroke.full_pose());
  const Reference& ref = stroke.reference();
  const double dt = 4.0 / (n - 1);
  // ω* is the turning rate, 1.2 rad over 4 s about the tool's y (in the base frame).
  const Vec3 w_mid = ref.angular_velocity[n / 2];
  EXPECT_NEAR(w_mid.norm(), 1.2 / 4.0, 1e-6);
  EXPECT_LT((ref.angular_velocity.back()).norm(), 1e-15);
  EXPECT_NEAR(OrientationError(ref.orientation[n / 2 + 1], ref.orientation[n / 2]).norm(),
              1.2 / (n - 1), 1e-9);
  static_cast<void>(dt);
  Vec3 v, w;
  stroke.Twist(points[n / 2], ref.orientation[n / 2], v, w);
  EXPECT_LT((w - w_mid).norm(), 1e-9);
  // At the end with a turned tool: only the pull, towards the end's orientation.
  const Quat turned = ExpMap(Vec3(0.3, 0, 0)) * ref.orientation.back();
  stroke.Twist(points.back(), turned, v, w);
  EXPECT_LT((w - 5.0 * OrientationError(ref.orientation.back(), turned)).norm(), 1e-9);
  EXPECT_LT(v.norm(), 1e-9);
}

// The reference forward pass in double, to check the fixed-size float path.
std::vector<double> Forward(const Mlp& mlp, const std::vector<double>& x) {
  std::vector<double> h = x;
  for (std::size_t k = 0; k < mlp.layers().size(); ++k) {
    const Mlp::Layer& l = mlp.layers()[k];
    std::vector<double> out(static_cast<std::size_t>(l.weight.rows()));
    for (int r = 0; r < l.weight.rows(); ++r) {
      double s = l.bias[r];
      for (int c = 0; c < l.weight.cols(); ++c)
        s += l.weight(r, c) * h[static_cast<std::size_t>(c)];
      out[static_cast<std::size_t>(r)] = k + 1 < mlp.layers().size() ? std::tanh(s) : s;
    }
    h = out;
  }
  return h;
}

TEST(FullPoseMlp, SevenToSixRunsThroughTheFixedPath) {
  const Mlp mlp = test::RandomMlp({7, 64, 64, 64, 6}, 5);
  EXPECT_TRUE(mlp.specialised());
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 50; ++i) {
    std::vector<double> x(7);
    float xf[7], y[6];
    for (int k = 0; k < 7; ++k) xf[k] = static_cast<float>(x[k] = u(rng));
    mlp.Evaluate(xf, y);
    const std::vector<double> ref = Forward(mlp, x);
    for (int k = 0; k < 6; ++k) EXPECT_NEAR(y[k], ref[static_cast<std::size_t>(k)], 1e-4);
  }
  // The position network keeps its path.
  EXPECT_TRUE(test::RandomMlp({3, 64, 64, 64, 3}, 5).specialised());
  EXPECT_FALSE(test::RandomMlp({7, 32, 6}, 5).specialised());
}

TEST(FullPoseLearned, RollsOutThePoseAndRoundTripsThroughItsFiles) {
  const Mlp mlp = test::RandomMlp({7, 64, 64, 64, 6}, 9, 0.2f);
  const Quat q0 = ExpMap(Vec3(2.9, 0.3, 0.0));  // near tool-down, w small
  LearnedMotionOptions o;
  o.reference_samples = 100;
  const LearnedMotion m(mlp, 4.0, Vec3(0.5, 0.0, 0.3), q0, o);
  ASSERT_TRUE(m.full_pose());
  const Reference& ref = m.reference();
  ASSERT_EQ(ref.orientation.size(), 100u);
  EXPECT_LT(Angle(ref.orientation[0], q0), 1e-12);
  for (std::size_t i = 0; i < ref.orientation.size(); ++i) {
    EXPECT_NEAR(ref.orientation[i].norm(), 1.0, 1e-12);
    // The stored ω* is the field's at the reference pose, in rad/s.
    Vec3 v, w;
    m.Twist(ref.position[i], ref.orientation[i], v, w);
    EXPECT_LT((w - ref.angular_velocity[i]).norm(), 1e-12);
  }
  // Consecutive samples are one RK4 period step apart: their rotation is ≈ ω* Δt.
  const double dt = 4.0 / 100;
  for (std::size_t i = 0; i + 1 < ref.orientation.size(); ++i) {
    const Vec3 step = OrientationError(ref.orientation[i + 1], ref.orientation[i]);
    const Vec3 mid = 0.5 * (ref.angular_velocity[i] + ref.angular_velocity[i + 1]) * dt;
    EXPECT_LT((step - mid).norm(), 0.05 * std::max(mid.norm(), 1e-3) + 1e-4) << i;
  }
  // The network sees q in the reference's hemisphere: −q gives the same twist.
  Vec3 v1, w1, v2, w2;
  m.Twist(ref.position[10], ref.orientation[10], v1, w1);
  m.Twist(ref.position[10], Quat(-ref.orientation[10].coeffs()), v2, w2);
  EXPECT_EQ(v1, v2);
  EXPECT_EQ(w1, w2);
  const auto dir = test::ScratchDir();
  SaveMotionModel((dir / "pose").string(), m);
  const Result<MotionModel> back = LoadMotionModel((dir / "pose.json").string());
  ASSERT_TRUE(back.ok()) << back.diagnostics().front().message;
  const NominalMotion& b = *back.value().motion;
  ASSERT_TRUE(b.full_pose());
  for (std::size_t i = 0; i < ref.orientation.size(); i += 7) {
    EXPECT_LT(Angle(b.reference().orientation[i], ref.orientation[i]), 1e-9);
    Vec3 vb, wb, va, wa;
    const Quat q = ExpMap(Vec3(0.05, -0.02, 0.1)) * ref.orientation[i];
    m.Twist(ref.position[i] + Vec3(0.01, 0, 0), q, va, wa);
    b.Twist(ref.position[i] + Vec3(0.01, 0, 0), q, vb, wb);
    EXPECT_LT((va - vb).norm(), 1e-12);
    EXPECT_LT((wa - wb).norm(), 1e-12);
  }
}

TEST(FullPoseFiles, FourierAndStrokeRoundTrip) {
  const int n = 120;
  std::vector<double> phases;
  std::vector<Vec3> points;
  std::vector<Quat> quats;
  for (int i = 0; i < n; ++i) {
    phases.push_back(2 * kPi * i / n);
    points.push_back(LoopPosition(phases.back()));
    quats.push_back(LoopOrientation(phases.back()));
  }
  FourierCurve::Options o;
  o.harmonics = 3;
  const FourierCurve fit = FourierCurve::FitPhased(phases, points, 2.5, o);
  const FourierCurve loop(fit.cosine_coefficients(), fit.sine_coefficients(), 2.5, o,
                          FourierCurve::FitOrientation(phases, quats, 3, 4.0));
  const StrokeMotion stroke(points, quats, 2.5, 20.0, 6.0);
  const auto dir = test::ScratchDir();
  SaveMotionModel((dir / "loop").string(), loop);
  SaveMotionModel((dir / "stroke").string(), stroke);
  for (const auto& [name, original] :
       {std::pair<std::string, const NominalMotion*>{"loop", &loop}, {"stroke", &stroke}}) {
    const Result<MotionModel> back = LoadMotionModel((dir / (name + ".json")).string());
    ASSERT_TRUE(back.ok()) << back.diagnostics().front().message;
    const NominalMotion& b = *back.value().motion;
    ASSERT_TRUE(b.full_pose()) << name;
    for (int i = 0; i < n; i += 11) {
      const Vec3 x = points[static_cast<std::size_t>(i)] + Vec3(0.004, -0.003, 0.002);
      const Quat q = ExpMap(Vec3(0.1, 0.2, -0.1)) * quats[static_cast<std::size_t>(i)];
      Vec3 va, wa, vb, wb;
      original->Twist(x, q, va, wa);
      b.Twist(x, q, vb, wb);
      EXPECT_LT((va - vb).norm(), 1e-9) << name;
      EXPECT_LT((wa - wb).norm(), 1e-9) << name;
    }
  }
}

TEST(FullPoseFiles, BadOrientationsAreReportedWithTheirPlace) {
  const auto dir = test::ScratchDir();
  const Mlp mlp = test::RandomMlp({7, 64, 64, 64, 6}, 4);
  LearnedMotionOptions o;
  o.reference_samples = 10;
  SaveMotionModel((dir / "m").string(),
                  LearnedMotion(mlp, 2.0, Vec3(0.5, 0, 0.3), Quat(0, 1, 0, 0), o));
  std::ifstream in(dir / "m.json");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto load_with = [&](const std::string& changed) {
    std::ofstream(dir / "m.json", std::ios::trunc) << changed;
    return LoadMotionModel((dir / "m.json").string());
  };
  // No orientation for a 7 → 6 network.
  const std::size_t at = text.find("\"orientation\"");
  ASSERT_NE(at, std::string::npos);
  std::string renamed = text;
  renamed.replace(at, 13, "\"orientatiox\"");
  Result<MotionModel> r = load_with(renamed);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.diagnostics().front().message.find("orientation"), std::string::npos);
  // A quaternion that is not unit.
  std::string scaled = text;
  const std::size_t open = scaled.find('[', scaled.find('[', at) + 1);
  scaled.insert(scaled.find_first_of("0123456789", open), "3");  // w = 0.0 becomes 30.0
  r = load_with(scaled);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.diagnostics().front().message.find("not a unit quaternion"), std::string::npos)
      << r.diagnostics().front().message;
  EXPECT_GT(r.diagnostics().front().location.line, 1);
}

// A full-pose Fourier loop's orientation with another number of coefficients than its
// position's, and a full-pose stroke with fewer orientations than points: errors placed
// at the orientation's keys (not at the position's keys of the same name).
TEST(FullPoseFiles, MismatchedCountsAreReportedAtTheOrientation) {
  const auto dir = test::ScratchDir();
  std::vector<double> phases;
  std::vector<Vec3> points;
  std::vector<Quat> quats;
  for (int i = 0; i < 40; ++i) {
    phases.push_back(2 * kPi * i / 40);
    points.push_back(LoopPosition(phases.back()));
    quats.push_back(LoopOrientation(phases.back()));
  }
  FourierCurve::Options o;
  o.harmonics = 3;
  const FourierCurve fit = FourierCurve::FitPhased(phases, points, 2.0, o);
  SaveMotionModel((dir / "loop").string(),
                  FourierCurve(fit.cosine_coefficients(), fit.sine_coefficients(), 2.0, o,
                               FourierCurve::FitOrientation(phases, quats, 3, 5.0)));
  SaveMotionModel((dir / "stroke").string(), StrokeMotion(points, quats, 2.0, 20.0, 5.0));
  auto read = [&](const char* name) {
    std::ifstream in(dir / name);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  auto load_with = [&](const char* name, const std::string& text) {
    std::ofstream(dir / name, std::ios::trunc) << text;
    return LoadMotionModel((dir / name).string());
  };
  // The loop: drop the orientation's last sine coefficient.
  std::string loop = read("loop.json");
  const std::size_t orientation = loop.find("\"orientation\": {");
  ASSERT_NE(orientation, std::string::npos);
  const std::size_t b = loop.find("\"b\"", orientation);
  ASSERT_NE(b, std::string::npos);
  // The orientation's b with H coefficients instead of H + 1.
  const std::size_t open = loop.find('[', b);
  std::size_t depth = 0, close = open;
  for (; close < loop.size(); ++close) {
    if (loop[close] == '[') ++depth;
    if (loop[close] == ']' && --depth == 0) break;
  }
  const std::string shorter =
      loop.substr(0, open) + "[[0, 0, 0], [0, 0, 0], [0, 0, 0]]" + loop.substr(close + 1);
  Result<MotionModel> r = load_with("loop.json", shorter);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.diagnostics().front().message.find("as the position's"), std::string::npos)
      << r.diagnostics().front().message;
  // Placed at the orientation object, after the position's coefficients.
  const SourceLocation at = r.diagnostics().front().location;
  int line_of_orientation = 1;
  for (std::size_t i = 0; i < orientation; ++i) line_of_orientation += shorter[i] == '\n';
  EXPECT_EQ(at.line, line_of_orientation);
  // The stroke: one orientation fewer than points.
  std::string stroke = read("stroke.json");
  const std::size_t q = stroke.find("\"orientation\": [");
  ASSERT_NE(q, std::string::npos);
  const std::size_t first = stroke.find('[', q + 16);  // the first quaternion
  const std::size_t end_first = stroke.find(']', first);
  std::string fewer = stroke;
  fewer.erase(first, end_first - first + 1);
  fewer.erase(first, fewer.find('[', first) - first);  // the comma and space after it
  r = load_with("stroke.json", fewer);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.diagnostics().front().message.find("one orientation per point"), std::string::npos)
      << r.diagnostics().front().message;
}

}  // namespace
}  // namespace rtlplan::ds
