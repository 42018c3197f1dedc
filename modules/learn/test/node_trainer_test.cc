// The Neural-ODE trainer: a few seconds of training must lower the loss and give a
// rollout within a loose bound. The full recipe, with the targets, runs when
// RTLPLAN_FULL_TRAINING=1 (about a minute and a half of one core).
#include "rtlplan/learn/node_trainer.h"

#include <gtest/gtest.h>

#include <cstdlib>

#include "rtlplan/ds/motion_model.h"
#include "rtlplan/learn/evaluate.h"
#include "example_patterns.h"
#include "rtlplan/learn/synthetic.h"

namespace rtlplan::learn {
namespace {

TEST(NodeTrainer, ShortTrainingLowersTheLossAndTracksTheDemo) {
  const auto demos = GenerateDemonstrations(test::ExamplePattern("wipe_left"), 1, 3);
  NodeTrainOptions o;
  o.phases = {{8, 150, 3e-3}};
  o.check_every = 25;
  o.max_seconds = 0.0;  // bounded by the 150 iterations, never by the clock (issue 12)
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

}  // namespace
}  // namespace rtlplan::learn
