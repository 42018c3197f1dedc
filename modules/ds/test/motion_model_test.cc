// Learned motions and model files: the reference rollout, save/load round trips
// for both methods, and diagnostics for broken model files.
#include "rtlplan/ds/motion_model.h"

#include <gtest/gtest.h>

#include <fstream>
#include <numbers>

#include "ds_test_util.h"

namespace rtlplan::ds {
namespace {

constexpr double kPi = std::numbers::pi;

// A hand-made "learned" field with a limit cycle of radius 0.1 around (0.5, 0, 0.2) in
// the plane z = 0.2, one turn per normalised time unit: dx/ds = 2π (−y, x) + pull.
Mlp CycleLikeMlp() { return test::RandomMlp({3, 64, 64, 64, 3}, 11, 0.2f); }

TEST(LearnedMotion, ReferenceIsTheRk4RolloutOfTheField) {
  const Mlp mlp = CycleLikeMlp();
  const Vec3 start(0.5, 0.1, 0.2);
  LearnedMotionOptions o;
  o.reference_samples = 50;
  o.periodic = false;
  const LearnedMotion m(mlp, 10.0, start, o);
  const Reference& r = m.reference();
  ASSERT_EQ(r.position.size(), 50u);
  EXPECT_EQ(r.position[0], start);
  // A finer independent rollout agrees at the samples.
  const auto fine = Rollout([&](const Vec3& x) { return m.NormalisedVelocity(x); }, start,
                            1.0 / (49 * 64), 49 * 64);
  for (int i = 0; i < 50; ++i)
    EXPECT_LT((r.position[i] - fine[static_cast<std::size_t>(i * 64)]).norm(), 1e-6);
  // Velocities in m/s: dx/ds / T.
  EXPECT_LT((r.velocity[3] - m.NormalisedVelocity(r.position[3]) / 10.0).norm(), 1e-12);
  EXPECT_LT((m.Velocity(start) * 10.0 - mlp.Evaluate3(start)).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(r.period, 10.0);
}

TEST(MotionModel, NodeModelRoundTripsThroughNpyAndJson) {
  const auto dir = test::ScratchDir();
  LearnedMotionOptions o;
  o.look_ahead = 2;
  const LearnedMotion m(CycleLikeMlp(), 14.71, Vec3(0.5, 0.1, 0.2), o);
  SaveMotionModel((dir / "wipe").string(), m, R"({"demos": ["a.csv"], "rmse_mm": 3.2})");
  EXPECT_EQ(std::filesystem::file_size(dir / "wipe.npy"), 36108u);
  for (const std::string name : {"wipe.json", "wipe.npy", "wipe"}) {
    const auto r = LoadMotionModel((dir / name).string());
    ASSERT_TRUE(r.ok()) << name << ": " << r.diagnostics()[0].message;
    EXPECT_EQ(r.value().method, "node");
    const NominalMotion& back = *r.value().motion;
    EXPECT_EQ(back.reference().look_ahead, 2);
    EXPECT_TRUE(back.reference().periodic);
    ASSERT_EQ(back.reference().position.size(), m.reference().position.size());
    for (std::size_t i = 0; i < m.reference().position.size(); i += 17)
      EXPECT_LT((back.reference().position[i] - m.reference().position[i]).norm(), 1e-12);
    const Vec3 x(0.47, 0.03, 0.21);
    EXPECT_LT((back.Velocity(x) - m.Velocity(x)).norm(), 1e-12);
    EXPECT_NE(r.value().training_json.find("rmse_mm"), std::string::npos);
  }
}

TEST(MotionModel, FourierModelRoundTrips) {
  const auto dir = test::ScratchDir();
  std::vector<Vec3> pts;
  for (int i = 0; i < 100; ++i) {
    const double phi = 2 * kPi * i / 100;
    pts.emplace_back(0.5 + 0.1 * std::cos(phi), 0.08 * std::sin(phi) + 0.01 * std::sin(2 * phi),
                     0.02);
  }
  const FourierCurve c = FourierCurve::Fit(pts, 9.0, {.harmonics = 6, .gain = 15.0});
  SaveMotionModel((dir / "loop.json").string(), c);
  EXPECT_FALSE(std::filesystem::exists(dir / "loop.npy"));
  const auto r = LoadMotionModel((dir / "loop.json").string());
  ASSERT_TRUE(r.ok()) << r.diagnostics()[0].message;
  EXPECT_EQ(r.value().method, "fourier");
  const Vec3 x(0.58, 0.02, 0.03);
  EXPECT_LT((r.value().motion->Velocity(x) - c.Velocity(x)).norm(), 1e-12);
}

TEST(MotionModel, BrokenModelFilesGiveDiagnostics) {
  const auto dir = test::ScratchDir();
  const LearnedMotion m(CycleLikeMlp(), 5.0, Vec3(0.5, 0.1, 0.2), {});
  SaveMotionModel((dir / "good").string(), m);
  std::ifstream in(dir / "good.json");
  const std::string good((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto load_with = [&](const std::string& text) {
    std::ofstream(dir / "m.json") << text;
    std::filesystem::copy_file(dir / "good.npy", dir / "m.npy",
                               std::filesystem::copy_options::overwrite_existing);
    return LoadMotionModel((dir / "m.json").string());
  };
  {
    const auto r = load_with("{\n  \"format\": \"rtlplan-motion\",\n  \"version\": 1,,\n}");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.diagnostics()[0].location.line, 3);
    EXPECT_NE(r.diagnostics()[0].message.find("invalid JSON"), std::string::npos);
  }
  {
    std::string t = good;
    t.replace(t.find("\"duration\": 5"), 13, "\"duration\": -5");
    const auto r = load_with(t);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(
        r.diagnostics()[0].message.find("'duration' must be a finite number in [0.001, 3600]"),
        std::string::npos)
        << r.diagnostics()[0].message;
    EXPECT_GT(r.diagnostics()[0].location.line, 1);
  }
  {
    std::string t = good;
    const std::size_t at = t.find("\"layers\"");
    t.replace(t.find("64", at), 2, "32");
    const auto r = load_with(t);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.diagnostics()[0].message.find("'layers' does not match"), std::string::npos);
  }
  {
    std::filesystem::remove(dir / "good.npy");
    const auto r = LoadMotionModel((dir / "good.json").string());
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.diagnostics()[0].source.find("good.npy"), std::string::npos);
  }
  EXPECT_FALSE(LoadMotionModel((dir / "absent.json").string()).ok());
}

// 100,000 nested '[' crashed the JSON library's recursion; values of the
// wrong type came back as the library's own message; out-of-range values got in.
TEST(MotionModel, HostileSidecarsGiveLocatedMessages) {
  const auto dir = test::ScratchDir();
  const LearnedMotion m(CycleLikeMlp(), 5.0, Vec3(0.5, 0.1, 0.2), {});
  SaveMotionModel((dir / "good").string(), m);
  std::ifstream in(dir / "good.json");
  const std::string good((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto load_with = [&](const std::string& text) {
    std::ofstream(dir / "m.json") << text;
    std::filesystem::copy_file(dir / "good.npy", dir / "m.npy",
                               std::filesystem::copy_options::overwrite_existing);
    return LoadMotionModel((dir / "m.json").string());
  };
  struct Case {
    std::string from, to, says;
  };
  for (const Case& c : std::vector<Case>{
           {"\"duration\": 5", "\"duration\": 1e999", "invalid JSON"},
           {"\"look_ahead\": 0", "\"look_ahead\": -1", "'look_ahead' must lie in [0, 100000]"},
           {"\"periodic\": true", "\"periodic\": \"yes\"", "'periodic' must be true or false"},
           {"\"activation\": \"tanh\"", "\"activation\": 3", "'activation' must be a string"},
           {"\"weights\": \"good.npy\"", "\"weights\": \"../../etc/passwd\"",
            "'weights' names a file next to the sidecar"},
       }) {
    std::string t = good;
    const std::size_t at = t.find(c.from);
    ASSERT_NE(at, std::string::npos) << c.from;
    t.replace(at, c.from.size(), c.to);
    const auto r = load_with(t);
    ASSERT_FALSE(r.ok()) << c.to;
    EXPECT_NE(r.diagnostics()[0].message.find(c.says), std::string::npos)
        << c.to << ": " << r.diagnostics()[0].message;
    EXPECT_GE(r.diagnostics()[0].location.line, 1) << c.to;
    EXPECT_NE(r.diagnostics()[0].source.find("m.json"), std::string::npos);
  }
  {
    const auto r = load_with(std::string(100000, '[') + std::string(100000, ']'));
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.diagnostics()[0].message.find("nested more than 64 levels"), std::string::npos);
    EXPECT_EQ(r.diagnostics()[0].location.column, 65);
  }
}

}  // namespace
}  // namespace rtlplan::ds
