// The Fourier method on the synthetic demos of every motion of the example recipe
// files: fit, cycle, period, the report and the plot, and the model file it writes.
#include <gtest/gtest.h>

#include <filesystem>

#include "rtlplan/ds/motion_model.h"
#include "rtlplan/learn/evaluate.h"
#include "example_patterns.h"
#include "rtlplan/learn/synthetic.h"

namespace rtlplan::learn {
namespace {

TEST(LearnFourier, FitsEveryMotionWithAnAttractingCycle) {
  const std::vector<MotionPattern> patterns = test::ExamplePatterns();
  ASSERT_EQ(patterns.size(), 6u);
  for (const MotionPattern& m : patterns) {
    const auto demos = GenerateDemonstrations(m, 3, 1);
    const ds::FourierCurve curve = LearnFourier(demos, {.harmonics = 20, .gain = 20.0});
    const MotionReport r = EvaluateMotion(curve, demos, {.perturbation = 0.03, .starts = 6});
    for (const double e : r.rmse) EXPECT_LT(e, 0.005) << m.name;
    EXPECT_LT(r.path_distance_max, 0.006) << m.name;
    EXPECT_EQ(r.diverged, 0) << m.name;
    EXPECT_NEAR(r.period, r.demo_period, 0.01 * r.demo_period) << m.name;
  }
}

TEST(LearnFourier, ReportPlotAndModelFile) {
  const auto demos = GenerateDemonstrations(test::ExamplePattern("wipe_right"), 2, 5);
  const ds::FourierCurve curve = LearnFourier(demos, {.harmonics = 12});
  const MotionReport r = EvaluateMotion(curve, demos, {.starts = 3, .periods = 2});
  const std::string text = FormatReport(r);
  EXPECT_NE(text.find("RMSE"), std::string::npos);
  EXPECT_NE(text.find("period"), std::string::npos);
  const std::string svg = PlotSvg(curve, demos, r, "wipe_right & co <test>");
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_EQ(std::count(svg.begin(), svg.end(), '<') - std::count(svg.begin(), svg.end(), '>'), 0);
  EXPECT_NE(svg.find("&amp; co &lt;test&gt;"), std::string::npos);
  EXPECT_GE(std::count(svg.begin(), svg.end(), 'p'), 5);
  const auto dir = std::filesystem::temp_directory_path() / "rtlplan_fourier_model";
  std::filesystem::create_directories(dir);
  ds::SaveMotionModel((dir / "wipe").string(), curve, "{\"method\": \"fourier\"}");
  const auto back = ds::LoadMotionModel((dir / "wipe.json").string());
  ASSERT_TRUE(back.ok());
  EXPECT_LT(
      (back.value().motion->Velocity(demos[0].position[10]) - curve.Velocity(demos[0].position[10]))
          .norm(),
      1e-12);
}

}  // namespace
}  // namespace rtlplan::learn
