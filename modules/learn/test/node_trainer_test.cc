// The Neural-ODE trainer: a few seconds of training must lower the loss and give a
// rollout within a loose bound. The full recipe, with the targets, runs when
// RTLPLAN_FULL_TRAINING=1: on three demos, and on a loop whose end misses its start
// (about a minute and a half of one core each).
#include "rtlplan/learn/node_trainer.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <numbers>

#include "example_patterns.h"
#include "rtlplan/ds/motion_model.h"
#include "rtlplan/learn/evaluate.h"
#include "rtlplan/learn/learn.h"
#include "rtlplan/learn/synthetic.h"

namespace rtlplan::learn {
namespace {

TEST(NodeTrainer, ShortTrainingLowersTheLossAndTracksTheDemo) {
  const auto demos = GenerateDemonstrations(test::ExamplePattern("wipe_left"), 1, 3);
  NodeTrainOptions o;
  o.field_iterations = 0;  // shooting alone
  o.phases = {{8, 150, 3e-3}};
  o.check_every = 25;
  o.period_tolerance = 0;  // the fit alone (150 iterations seldom come round the loop)
  o.max_seconds = 0.0;     // bounded by the 150 iterations, never by the clock
  int calls = 0;
  const auto r = TrainNode(demos, o, [&](const NodeProgress& p) {
    ++calls;
    EXPECT_EQ(p.total, 150);
  });
  if (!NodeTrainerAvailable()) {
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.diagnostics()[0].message.find("--method fourier"), std::string::npos);
    GTEST_SKIP() << "built without libtorch";
  }
  ASSERT_TRUE(r.ok()) << r.diagnostics()[0].message;
  EXPECT_EQ(calls, r.value().iterations);
  EXPECT_EQ(r.value().iterations, 150);
  EXPECT_LT(r.value().last_loss, 0.5 * r.value().first_loss);
  // Loose: a few seconds of training follow the 1.9 m loop to within 5 % of its length
  // (an untrained network's rollout wanders off by tens of centimetres).
  EXPECT_LT(r.value().best_rmse, 0.1);
  EXPECT_NEAR(RolloutRmse(r.value().mlp, demos[0]), r.value().best_rmse, 1e-9);
  EXPECT_EQ(r.value().mlp.sizes(), (std::vector<int>{3, 64, 64, 64, 3}));
}

// Checkpoints judged against other demos (Learn's recordings, while the network learns
// from the Fourier curve through them): the best one's RMSE is its rollout's against
// those, with its time scale folded in, and that scale keeps its cycle's period within
// 0.4 % of the demos'. The time scale is the least RMSE's in that range.
TEST(NodeTrainer, CheckpointsAreJudgedAgainstTheJudgedDemosWithTheirTimeScale) {
  if (!NodeTrainerAvailable()) GTEST_SKIP() << "built without libtorch";
  const std::vector<ds::Demonstration> recorded = test::GappedWipeRight(0.03);
  std::vector<ds::Demonstration> taught = recorded;
  const ds::FourierCurve curve = LearnFourier(recorded);
  const std::size_t n = taught[0].position.size();
  for (std::size_t i = 0; i < n; ++i)
    taught[0].position[i] = curve.Position(2 * std::numbers::pi * static_cast<double>(i) / (n - 1));
  NodeTrainOptions o;
  o.field_iterations = 0;  // shooting alone
  o.phases = {{8, 400, 3e-3}};
  o.judged = recorded;
  const auto r = TrainNode(taught, o);
  ASSERT_TRUE(r.ok()) << r.diagnostics()[0].message;
  EXPECT_NEAR(RolloutRmse(r.value().mlp, recorded[0]), r.value().best_rmse, 1e-9);
  const double period = RolloutPeriod(r.value().mlp, recorded[0]);
  ASSERT_GT(period, 0.0) << "400 iterations come round the loop";
  EXPECT_NEAR(period, 1.0, 0.0041);
  const auto scaled = [&](double c) {
    std::vector<ds::Mlp::Layer> layers = r.value().mlp.layers();
    layers.back().weight *= static_cast<float>(c);
    layers.back().bias *= static_cast<float>(c);
    return ds::Mlp(std::move(layers));
  };
  // Within the period's range, neither a slower nor a faster field does better.
  for (const double c : {0.999, 1.001}) {
    const ds::Mlp other = scaled(c);
    if (std::abs(RolloutPeriod(other, recorded[0]) - 1.0) <= 0.004) {
      EXPECT_GE(RolloutRmse(other, recorded[0]), r.value().best_rmse - 1e-6) << c;
    }
  }
  // With no period constraint, the least RMSE's scale within [0.95, 1.05].
  o.period_tolerance = 0;
  const auto free = TrainNode(taught, o);
  ASSERT_TRUE(free.ok());
  EXPECT_GE(free.value().time_scale, 0.95);
  EXPECT_LE(free.value().time_scale, 1.05);
  // One judged demo per training demo, with its samples.
  o.judged.push_back(recorded[0]);
  EXPECT_FALSE(TrainNode(taught, o).ok());
  o.judged = {ds::Resample(recorded[0], 150)};
  EXPECT_FALSE(TrainNode(taught, o).ok());
}

// The field regressed onto the demo's curve alone, without a single rollout in training
// (600 iterations), comes round the loop and stays near it: its cycle's period is the
// demo's within 2 %, and its one-period rollout is within 2 cm of the 1.9 m loop (an
// untrained field's wanders off by tens of centimetres).
TEST(NodeTrainer, TheFieldRegressedOntoTheCurveComesRoundTheLoop) {
  if (!NodeTrainerAvailable()) GTEST_SKIP() << "built without libtorch";
  const auto demos = GenerateDemonstrations(test::ExamplePattern("wipe_left"), 1, 3);
  NodeTrainOptions o;
  o.field_iterations = 600;
  o.phases.clear();
  o.period_tolerance = 0;
  int calls = 0;
  const auto r = TrainNode(demos, o, [&](const NodeProgress& p) {
    ++calls;
    EXPECT_EQ(p.total, 600);
  });
  ASSERT_TRUE(r.ok()) << r.diagnostics()[0].message;
  EXPECT_EQ(calls, 600);
  EXPECT_EQ(r.value().iterations, 600);
  EXPECT_LT(r.value().best_rmse, 0.02);  // 6.3 mm measured (release build)
  EXPECT_NEAR(RolloutRmse(r.value().mlp, demos[0]), r.value().best_rmse, 1e-9);
  const double period = RolloutPeriod(r.value().mlp, demos[0]);
  EXPECT_NEAR(period, 1.0, 0.02);
  // Neither phase can be empty when the other is.
  o.field_iterations = 0;
  EXPECT_FALSE(TrainNode(demos, o).ok());
}

TEST(NodeTrainer, FullRecipeMeetsTheTargets) {
  if (std::getenv("RTLPLAN_FULL_TRAINING") == nullptr)
    GTEST_SKIP() << "set RTLPLAN_FULL_TRAINING=1";
  if (!NodeTrainerAvailable()) GTEST_SKIP() << "built without libtorch";
  const auto demos = GenerateDemonstrations(test::ExamplePattern("wipe_left"), 3, 1);
  const auto r = TrainNode(demos, NodeTrainOptions{});
  ASSERT_TRUE(r.ok()) << r.diagnostics()[0].message;
  double duration = 0;
  for (const auto& d : demos) duration += d.duration / 3;
  const ds::LearnedMotion motion(r.value().mlp, duration, demos[0].position[0], {});
  const MotionReport report = EvaluateMotion(motion, demos);
  std::cout << FormatReport(report) << "trained " << r.value().iterations << " iterations in "
            << r.value().seconds << " s\n";
  for (const double e : report.rmse) EXPECT_LE(e, 0.005);
  EXPECT_LE(report.path_distance_max, 0.006);
  EXPECT_LE(r.value().seconds, 90.0);
}

// A loop whose end misses its start by 3 cm, learned from the Fourier curve through it and
// judged as recorded (the opt-in full recipe; the regression suite's loops are in
// recordings_test.cc).
TEST(NodeTrainer, FullRecipeLearnsALoopWhoseEndMissesItsStart) {
  if (std::getenv("RTLPLAN_FULL_TRAINING") == nullptr)
    GTEST_SKIP() << "set RTLPLAN_FULL_TRAINING=1";
  if (!NodeTrainerAvailable()) GTEST_SKIP() << "built without libtorch";
  std::vector<ds::Demonstration> demos = test::GappedWipeRight(0.03);
  const ds::Demonstration& d = demos.front();
  LearnOptions o;
  o.method = "node";
  const auto r = Learn(demos, o);
  ASSERT_TRUE(r.ok()) << r.diagnostics()[0].message;
  const MotionReport& report = r.value().report;
  std::cout << FormatReport(report) << "trained in " << r.value().seconds << " s\n";
  EXPECT_LE(report.rmse[0], 0.005);
  EXPECT_NEAR(report.period, d.duration, 0.005 * d.duration);
  EXPECT_EQ(report.diverged, 0);
  EXPECT_LE(r.value().seconds, 90.0);
}

}  // namespace
}  // namespace rtlplan::learn
