// The regression suite of docs/learning.md §9: recordings shaped like a lab's (the
// recipes of test/data/recordings.yaml, written as the authors publish them, float32 .npy
// pairs, and read back), each learned with the default options, must reach the figures
// its recipe names. By default one demo of each motion, with the Fourier method (and
// strokes run once); RTLPLAN_FULL_TRAINING=1 learns both demos, and each loop with the
// Neural ODE too (about a minute of one core each).
#include <unistd.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "rtlplan/ds/demonstration.h"
#include "rtlplan/ds/npy.h"
#include "rtlplan/learn/demo_recipe.h"
#include "rtlplan/learn/evaluate.h"
#include "rtlplan/learn/learn.h"
#include "rtlplan/learn/node_trainer.h"
#include "rtlplan/learn/synthetic.h"
#include "rtlplan/testing/testing.h"

namespace rtlplan::learn {
namespace {

bool Full() { return std::getenv("RTLPLAN_FULL_TRAINING") != nullptr; }

struct Recorded {
  MotionPattern pattern;
  std::vector<ds::Demonstration> demos;  // as read back from the .npy pair
  std::filesystem::path orig;            // the _orig.npy file
};

// Every motion of the suite: two demos each (seed 1), written as the authors' pair and
// read back from the _orig file, as `rtlplan learn` reads them.
const std::vector<Recorded>& Recordings() {
  static const std::vector<Recorded> all = [] {
    std::vector<Recorded> out;
    const auto file = testing::SourceDir() / "modules/learn/test/data/recordings.yaml";
    auto patterns = LoadDemoRecipesFile(file.string());
    EXPECT_TRUE(patterns.ok()) << RenderFromFiles(patterns.diagnostics());
    if (!patterns.ok()) return out;
    const auto dir = std::filesystem::temp_directory_path() /
                     ("rtlplan_recordings_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    for (const MotionPattern& m : patterns.value()) {
      std::string why;
      EXPECT_TRUE(ds::WriteAuthorsNpy(dir.string(), m.name, GenerateDemonstrations(m, 2, 1), &why))
          << why;
      Recorded r{m, {}, dir / ("trajectory_data_" + m.name + "_orig.npy")};
      auto read = ds::LoadDemonstrations(r.orig.string());
      EXPECT_TRUE(read.ok()) << m.name;
      if (read.ok()) r.demos = std::move(read).value();
      out.push_back(std::move(r));
    }
    return out;
  }();
  return all;
}

bool Open(const Recorded& r) { return r.pattern.recording && r.pattern.recording->open(); }

// The recordings have the lab recordings' properties (docs/learning.md §9): gaps of
// 0.5-3 cm, 14x speed variation, repeated samples, strokes of 11-81 cm, turns of 1.2 rad.
TEST(Recordings, HaveTheLabRecordingsProperties) {
  const auto& all = Recordings();
  ASSERT_EQ(all.size(), 11u);
  int loops = 0, strokes = 0, paused = 0;
  double widest_gap = 0, narrowest_gap = 1, shortest = 1, longest = 0, turned = 0;
  for (const Recorded& r : all) {
    ASSERT_TRUE(r.pattern.recording && r.pattern.check) << r.pattern.name;
    // Stored as float32, as the authors' files are.
    const auto arrays = ds::ReadNpyFile(r.orig.string());
    ASSERT_TRUE(arrays.ok());
    EXPECT_FALSE(arrays.value()[0].float64);
    EXPECT_EQ(arrays.value()[0].shape[2], r.pattern.recording->samples > 0
                                              ? r.pattern.recording->samples
                                              : 200);  // (D, 1, N, 7)
    ASSERT_EQ(r.demos.size(), 2u);
    for (const ds::Demonstration& d : r.demos) {
      const std::size_t n = d.position.size();  // resampled to 200, as rtlplan learn does
      // Repeated samples where the arm paused, exactly equal as read back.
      int repeats = 0;
      for (std::size_t i = 1; i < n; ++i) repeats += d.position[i] == d.position[i - 1];
      EXPECT_GE(repeats, r.pattern.recording->pauses * r.pattern.recording->pause_samples)
          << r.pattern.name;
      paused += repeats > 0;
      const double gap = (d.position.back() - d.position.front()).norm();
      if (Open(r)) {
        ++strokes;
        shortest = std::min(shortest, gap);
        longest = std::max(longest, gap);
      } else {
        ++loops;
        EXPECT_GE(gap, r.pattern.recording->gap_min - 0.002) << r.pattern.name;
        EXPECT_LE(gap, r.pattern.recording->gap_max + 0.006) << r.pattern.name;
        widest_gap = std::max(widest_gap, gap);
        narrowest_gap = std::min(narrowest_gap, gap);
        // The pace over 5 samples varies by an order of magnitude along the loop.
        std::vector<double> pace;
        for (std::size_t i = 5; i < n; i += 5)
          pace.push_back((d.position[i] - d.position[i - 5]).norm());
        EXPECT_GT(*std::max_element(pace.begin(), pace.end()) /
                      *std::min_element(pace.begin(), pace.end()),
                  6.0)
            << r.pattern.name;
      }
      for (const Eigen::Vector4d& q : d.orientation) {
        const Eigen::Vector4d& q0 = d.orientation.front();
        turned = std::max(
            turned, OrientationError(Quat(q[0], q[1], q[2], q[3]), Quat(q0[0], q0[1], q0[2], q0[3]))
                        .norm());
      }
    }
  }
  EXPECT_EQ(loops, 10);
  EXPECT_EQ(strokes, 12);
  EXPECT_GE(paused, 8);
  EXPECT_LT(narrowest_gap, 0.0065);
  EXPECT_GT(widest_gap, 0.029);
  EXPECT_LT(shortest, 0.12);
  EXPECT_GT(longest, 0.80);
  EXPECT_GT(turned, 1.15);
}

// What a learned model must reach, as the recipe says: one-period (one-stroke) RMSE,
// period, orientation; and no bad fit.
void ExpectFigures(const Recorded& r, std::size_t demo, const LearnOptions& o) {
  const FitTarget& t = *r.pattern.check;
  const ds::Demonstration& d = r.demos[demo];
  LearnOptions options = o;
  if (r.pattern.turn) options.pose = "full";
  const auto learned = Learn({d}, options);
  ASSERT_TRUE(learned.ok()) << r.pattern.name << ": " << learned.diagnostics()[0].message;
  const LearnedModel& m = learned.value();
  const std::string what = r.pattern.name + " demo " + std::to_string(demo) + " (" + m.method + ")";
  std::cout << what << ": " << FormatReport(m.report);
  EXPECT_FALSE(m.bad_fit) << what << ": " << (m.warnings.empty() ? "" : m.warnings[0]);
  ASSERT_EQ(m.report.rmse.size(), 1u);
  EXPECT_LE(m.report.rmse[0], t.rmse) << what;
  if (Open(r)) {
    EXPECT_EQ(m.method, "stroke") << what;
    EXPECT_NEAR(m.report.demo_period, d.duration, 1e-9) << what;  // judged in the stroke's time
    EXPECT_LE(m.report.end_error, 0.005) << what;
  } else {
    EXPECT_LE(std::abs(m.report.period / m.report.demo_period - 1), t.period_error) << what;
  }
  if (t.orientation_rmse > 0) {
    ASSERT_EQ(m.report.orientation_rmse.size(), 1u) << what;
    EXPECT_LE(m.report.orientation_rmse[0], t.orientation_rmse) << what;
  }
}

TEST(Recordings, EveryKindReachesItsFigureWithTheDefaults) {
  for (const Recorded& r : Recordings()) {
    for (std::size_t demo = 0; demo < (Full() ? 2u : 1u); ++demo) ExpectFigures(r, demo, {});
  }
}

const Recorded& Recording(const std::string& name) {
  for (const Recorded& r : Recordings())
    if (r.pattern.name == name) return r;
  ADD_FAILURE() << "no recording " << name;
  return Recordings().front();
}

MotionReport Fourier(const ds::Demonstration& d, const FourierLearnOptions& o,
                     FourierOrder* order = nullptr) {
  return EvaluateMotion(LearnFourier({d}, o, order), {d}, {.starts = 2, .periods = 2});
}

// The order chosen by held-out error reaches the loops' figures where a wrong one would
// not: too few harmonics (10) miss every loop, the old default (20, unsmoothed) misses the
// 3 cm gap of `hands`, the most (49, unsmoothed) folds the curve at the resting start of
// `legs` (its rollout stalls there), and a start not held starts every rollout out of
// phase.
TEST(Recordings, AWrongOrderOrAFreeStartWouldMissTheFigures) {
  for (const char* name : {"wipe_left", "wipe_right", "legs", "hands"}) {
    const Recorded& r = Recording(name);
    const ds::Demonstration& d = r.demos[0];
    const double target = r.pattern.check->rmse;
    FourierOrder order;
    const MotionReport chosen = Fourier(d, {}, &order);
    EXPECT_TRUE(order.chosen);
    EXPECT_LE(chosen.rmse[0], target) << name;
    EXPECT_LE(std::abs(chosen.period / chosen.demo_period - 1), 0.005) << name;
    EXPECT_GT(Fourier(d, {.harmonics = 10}).rmse[0], 0.004) << name;
    FourierLearnOptions free;
    free.start_weight = 1.0;
    EXPECT_GT(Fourier(d, free).rmse[0], 0.008) << name;
  }
  EXPECT_GT(Fourier(Recording("hands").demos[0], {.harmonics = 20, .smoothing = 0}).rmse[0],
            Recording("hands").pattern.check->rmse);
  EXPECT_GT(Fourier(Recording("legs").demos[0], {.harmonics = 49, .smoothing = 0}).rmse[0], 0.005);
}

// The choice is printed and recorded: Learn's note names it, the sidecar keeps it with
// the held-out error of every H tried; a given --harmonics is said to be given.
TEST(Recordings, TheOrderChosenIsPrintedAndStored) {
  const ds::Demonstration& d = Recording("wipe_right").demos[0];
  const auto learned = Learn({d}, {});
  ASSERT_TRUE(learned.ok());
  const LearnedModel& m = learned.value();
  EXPECT_TRUE(m.order.chosen);
  EXPECT_GE(m.order.harmonics, 12);
  bool noted = false;
  for (const std::string& n : m.notes)
    noted |=
        n.find("order: " + std::to_string(m.order.harmonics) + " harmonics") != std::string::npos &&
        n.find("chosen by held-out error") != std::string::npos;
  EXPECT_TRUE(noted);
  const auto training = nlohmann::json::parse(m.training_json);
  EXPECT_EQ(training["harmonics"], m.order.harmonics);
  EXPECT_EQ(training["order"]["chosen_by"], "held-out stretches");
  EXPECT_EQ(training["order"]["folds"], 40);
  EXPECT_NEAR(training["order"]["held_out_rmse_m"].get<double>(), m.order.held_out, 1e-12);
  EXPECT_EQ(training["order"]["tried"].size(), m.order.tried.size());
  // The held-out error of the choice is the least of all those tried.
  for (const auto& [h, e] : m.order.tried) EXPECT_GE(e, m.order.held_out - 1e-15) << h;
  LearnOptions given;
  given.harmonics = 25;
  const auto fixed = Learn({d}, given);
  ASSERT_TRUE(fixed.ok());
  EXPECT_EQ(fixed.value().order.harmonics, 25);
  EXPECT_EQ(nlohmann::json::parse(fixed.value().training_json)["order"]["chosen_by"], "given");
}

TEST(Recordings, TheNeuralOdeReachesTheLoopsFiguresWithTheDefaults) {
  if (!Full()) GTEST_SKIP() << "set RTLPLAN_FULL_TRAINING=1";
  if (!NodeTrainerAvailable()) GTEST_SKIP() << "built without libtorch";
  LearnOptions o;
  o.method = "node";
  for (const Recorded& r : Recordings()) {
    if (Open(r)) continue;  // a stroke is run once whatever the method (tested above)
    ExpectFigures(r, 0, o);
  }
}

}  // namespace
}  // namespace rtlplan::learn
