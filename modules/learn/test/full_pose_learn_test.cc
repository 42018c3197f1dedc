// Learning full-pose motions: turning demos from a recipe, a Fourier loop over position
// and orientation, a turning stroke run once, and a full-pose network made elsewhere
// imported and judged again from its files.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>

#include "rtlplan/ds/motion_model.h"
#include "rtlplan/ds/npy.h"
#include "rtlplan/learn/demo_recipe.h"
#include "rtlplan/learn/evaluate.h"
#include "rtlplan/learn/learn.h"
#include "rtlplan/learn/synthetic.h"

namespace rtlplan::learn {
namespace {

constexpr double kPi = std::numbers::pi;

std::filesystem::path Scratch(const char* name) {
  const auto dir = std::filesystem::temp_directory_path() / (std::string("rtlplan_fp_") + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// A stir that tilts the spoon by up to 0.4 rad as it circles: the quaternions cross
// w = 0 (the tool points down).
std::vector<ds::Demonstration> TurningStir(int count) {
  const auto recipe = LoadDemoRecipes(R"(motions:
  stir:
    duration: 3.0
    strokes: {center: [0.40, -0.28, 0.07], stroke: [0.05, 0, 0], count: 1, travel: [0, 0.05, 0]}
    turn: {amplitude: [0.4, 0.25, 0], phase: [0, 1.5708, 0]}
)",
                                      "stir.yaml");
  EXPECT_TRUE(recipe.ok());
  return GenerateDemonstrations(recipe.value().front(), count, 5);
}

TEST(FullPoseLearn, TheRecipesTurnGoesIntoTheDemos) {
  const std::vector<ds::Demonstration> demos = TurningStir(1);
  const ds::Demonstration& d = demos.front();
  ASSERT_EQ(d.orientation.size(), d.position.size());
  double w_lo = 1, w_hi = -1, turned = 0;
  for (std::size_t i = 0; i < d.orientation.size(); ++i) {
    const Eigen::Vector4d& q = d.orientation[i];
    w_lo = std::min(w_lo, q[0]);
    w_hi = std::max(w_hi, q[0]);
    const Quat qi(q[0], q[1], q[2], q[3]);
    turned = std::max(turned, OrientationError(Quat(0, 1, 0, 0), qi).norm());
    if (i > 0) {
      EXPECT_GE(q.dot(d.orientation[i - 1]), 0.0) << "hemisphere kept at " << i;
    }
  }
  EXPECT_LT(w_lo, 0.0);
  EXPECT_GT(w_hi, 0.0);
  EXPECT_NEAR(turned, 0.4, 0.03);  // the amplitude, with tremor
  // Recipe mistakes are located.
  const auto bad = LoadDemoRecipes(R"(motions:
  stir:
    duration: 3.0
    strokes: {center: [0.4, 0, 0.1], stroke: [0.05, 0, 0], count: 1, travel: [0, 0.05, 0]}
    turn: {amplitude: [2.0, 0, 0]}
)",
                                   "bad.yaml");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.diagnostics().front().location.line, 5);
}

TEST(FullPoseLearn, AFourierLoopLearnsPositionAndOrientation) {
  const std::vector<ds::Demonstration> demos = TurningStir(2);
  LearnOptions o;
  o.method = "fourier";
  o.pose = "full";
  o.harmonics = 10;
  const auto learned = Learn(demos, o);
  ASSERT_TRUE(learned.ok()) << learned.diagnostics().front().message;
  const LearnedModel& m = learned.value();
  ASSERT_TRUE(m.motion->full_pose());
  ASSERT_EQ(m.report.orientation_rmse.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_LT(m.report.rmse[i], 0.005) << i;             // m
    EXPECT_LT(m.report.orientation_rmse[i], 0.02) << i;  // rad
  }
  EXPECT_NEAR(m.report.period, m.report.demo_period, 0.01 * m.report.demo_period);
  EXPECT_FALSE(m.bad_fit) << (m.warnings.empty() ? "" : m.warnings.front());
  EXPECT_NE(FormatReport(m.report).find("orientation RMSE"), std::string::npos);
  // Its files give the same motion, judged the same.
  const auto dir = Scratch("fourier");
  ds::SaveMotionModel((dir / "stir").string(), *m.motion, m.training_json);
  const auto loaded = ds::LoadMotionModel((dir / "stir.json").string());
  ASSERT_TRUE(loaded.ok()) << loaded.diagnostics().front().message;
  const auto again = EvaluateModel(*loaded.value().motion, demos, o);
  ASSERT_TRUE(again.ok());
  for (std::size_t i = 0; i < 2; ++i)
    EXPECT_NEAR(again.value().report.orientation_rmse[i], m.report.orientation_rmse[i], 1e-9);
  // A loose limit makes it a bad fit, said so.
  LearnOptions strict = o;
  strict.max_orientation_rmse = 1e-4;
  const auto judged = EvaluateModel(*loaded.value().motion, demos, strict);
  ASSERT_TRUE(judged.ok());
  EXPECT_TRUE(judged.value().bad_fit);
}

TEST(FullPoseLearn, WhatCannotBeLearnedFullPoseIsSaid) {
  std::vector<ds::Demonstration> demos = TurningStir(1);
  LearnOptions o;
  o.pose = "full";
  o.method = "node";
  auto r = Learn(demos, o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.diagnostics().front().message.find("positions only"), std::string::npos);
  o.method = "fourier";
  demos.front().orientation.clear();
  r = Learn(demos, o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.diagnostics().front().message.find("no orientations"), std::string::npos);
  o.pose = "sideways";
  EXPECT_FALSE(CheckLearnOptions(o).empty());
}

TEST(FullPoseLearn, ATurningStrokeRunsOnceWithItsOrientation) {
  // A scoop: 30 cm across and down into a bowl and up, the spoon turning by 0.8 rad.
  ds::Demonstration d;
  d.source = "scoop";
  d.duration = 3.0;
  std::mt19937_64 rng(1);
  std::normal_distribution<double> noise(0.0, 2e-4);
  for (int i = 0; i < 200; ++i) {
    const double s = i / 199.0;
    d.position.emplace_back(0.45 + 0.3 * s + noise(rng), -0.1 + noise(rng),
                            0.25 - 0.08 * std::sin(kPi * s) + noise(rng));
    const Quat q = Quat(0, 1, 0, 0) * ExpMap(Vec3(0, 0.8 * s, 0.1 * std::sin(kPi * s)));
    d.orientation.emplace_back(q.w(), q.x(), q.y(), q.z());
  }
  LearnOptions o;
  o.stroke = "once";
  o.pose = "full";
  const auto r = Learn({d}, o);
  ASSERT_TRUE(r.ok()) << r.diagnostics().front().message;
  EXPECT_EQ(r.value().method, "stroke");
  ASSERT_TRUE(r.value().motion->full_pose());
  ASSERT_EQ(r.value().report.orientation_rmse.size(), 1u);
  EXPECT_LT(r.value().report.rmse[0], 0.008);
  EXPECT_LT(r.value().report.orientation_rmse[0], 0.02);
}

// A full-pose network trained elsewhere, in the authors' .eqx layout (W0, b0, …, float32
// records; 7 → 64 → 64 → 64 → 6), with a demo that is its own rollout: imported, its
// report is near zero; written as a model and judged again, the same.
TEST(FullPoseLearn, AnImportedFullPoseNetworkRoundTripsThroughEval) {
  std::mt19937_64 rng(4);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<ds::NpyArray> arrays;
  for (const auto& [rows, cols] : {std::pair{64, 7}, {64, 64}, {64, 64}, {6, 64}}) {
    std::vector<double> w(static_cast<std::size_t>(rows * cols)), b(static_cast<std::size_t>(rows));
    for (double& x : w) x = 0.25 * n(rng) / std::sqrt(static_cast<double>(cols));
    for (double& x : b) x = 0.05 * n(rng);
    arrays.push_back({{rows, cols}, w});
    arrays.push_back({{rows}, b});
  }
  const auto dir = Scratch("import");
  ASSERT_TRUE(ds::WriteNpyFile((dir / "stir.eqx").string(), arrays));
  // The demo: the network's own pose rollout over T = 4 s from a tool-down start.
  auto mlp = ds::Mlp::FromArrays(arrays, "stir.eqx");
  ASSERT_TRUE(mlp.ok());
  ds::LearnedMotionOptions lo;
  lo.reference_samples = 200;
  const ds::LearnedMotion truth(mlp.value(), 4.0, Vec3(0.5, -0.2, 0.2), ExpMap(Vec3(3.0, 0.1, 0.0)),
                                lo);
  ds::Demonstration demo;
  demo.source = "stir_demo";
  demo.duration = 4.0;
  for (std::size_t i = 0; i < truth.reference().position.size(); ++i) {
    demo.position.push_back(truth.reference().position[i]);
    const Quat& q = truth.reference().orientation[i];
    demo.orientation.emplace_back(q.w(), q.x(), q.y(), q.z());
  }
  LearnOptions o;
  o.max_rmse = 0.5;  // a random field need not close its loop: judge the figures below
  o.max_period_error = 1.0;
  const auto imported = ImportNode((dir / "stir.eqx").string(), demo, o);
  ASSERT_TRUE(imported.ok()) << imported.diagnostics().front().message;
  const LearnedModel& m = imported.value();
  ASSERT_TRUE(m.motion->full_pose());
  ASSERT_EQ(m.report.orientation_rmse.size(), 1u);
  // The evaluation's rollout is the demo's, up to the two integrators (the reference's RK4
  // on q renormalised, the evaluation's RK4 through the exponential map): 0.2 mm, 0.17 mrad.
  EXPECT_LT(m.report.rmse[0], 1e-3);              // m
  EXPECT_LT(m.report.orientation_rmse[0], 1e-3);  // rad
  EXPECT_GT(
      OrientationError(truth.reference().orientation.back(), truth.reference().orientation.front())
          .norm(),
      0.05);  // the demo does turn
  ds::SaveMotionModel((dir / "stir").string(), *m.motion, m.training_json);
  const auto loaded = ds::LoadMotionModel((dir / "stir.json").string());
  ASSERT_TRUE(loaded.ok()) << loaded.diagnostics().front().message;
  const auto again = EvaluateModel(*loaded.value().motion, {demo}, o);
  ASSERT_TRUE(again.ok());
  EXPECT_NEAR(again.value().report.rmse[0], m.report.rmse[0], 1e-9);
  EXPECT_NEAR(again.value().report.orientation_rmse[0], m.report.orientation_rmse[0], 1e-9);
}

}  // namespace
}  // namespace rtlplan::learn
