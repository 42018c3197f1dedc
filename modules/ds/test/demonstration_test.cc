// Demonstration loaders on synthetic files in each format: the authors' .npy pair,
// CSV, and 2-D drawings; resampling; and the diagnostics for malformed files.
#include "rtlplan/ds/demonstration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>

#include "ds_test_util.h"
#include "rtlplan/ds/npy.h"

namespace rtlplan::ds {
namespace {

constexpr double kPi = std::numbers::pi;

Vec3 Loop(double s, int demo) {
  const double phi = 2 * kPi * s;
  return {0.45 + 0.1 * std::cos(phi) + 0.002 * demo, -0.25 + 0.12 * std::sin(phi), 0.02};
}

// Writes trajectory_data_<task>_orig.npy and its companion, as the authors do.
void WriteAuthorsPair(const std::filesystem::path& dir, const std::string& task, int d, int n,
                      const std::vector<double>& durations) {
  NpyArray poses, vel, ts, scaler, box;
  poses.shape = {d, 1, n, 7};
  vel.shape = poses.shape;
  ts.shape = {n};
  scaler.shape = {d, 1, 1};
  box.shape = {3, 2};
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
  for (int k = 0; k < d; ++k) {
    for (int i = 0; i < n; ++i) {
      const Vec3 p = Loop(static_cast<double>(i) / (n - 1), k);
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  NpyArray standard = poses;
  for (int k = 0; k < d; ++k) {
    for (int i = 0; i < n; ++i) {
      const Vec3 p = Loop(static_cast<double>(i) / (n - 1), k);
      // Tool pointing down, w crossing zero: (w, x, y, z) = (ε, 1, 0, 0) normalised, with
      // the sign flipped on every other sample (what a loader must repair).
      const double w = 0.05 * std::sin(2 * kPi * i / (n - 1));
      Eigen::Vector4d q(w, 1.0, 0.0, 0.01);
      q.normalize();
      if (i % 2 == 1) q = -q;
      for (int c = 0; c < 3; ++c) {
        poses.data.push_back(p[c]);
        standard.data.push_back(hi[c] > lo[c] ? (p[c] - lo[c]) / (hi[c] - lo[c]) : 0.0);
      }
      for (int c = 0; c < 4; ++c) {
        poses.data.push_back(q[c]);
        standard.data.push_back(q[c]);
      }
      for (int c = 0; c < 7; ++c) vel.data.push_back(99.0);  // noisy, unused
    }
    scaler.data.push_back(1.0 / durations[static_cast<std::size_t>(k)]);
  }
  for (int i = 0; i < n; ++i) ts.data.push_back(static_cast<double>(i) / (n - 1));
  for (int c = 0; c < 3; ++c) {
    box.data.push_back(lo[c]);
    box.data.push_back(hi[c]);
  }
  ASSERT_TRUE(
      WriteNpyFile((dir / ("trajectory_data_" + task + "_orig.npy")).string(), {poses, vel}));
  ASSERT_TRUE(WriteNpyFile((dir / ("trajectory_data_" + task + ".npy")).string(),
                           {standard, vel, ts, scaler, box}));
}

TEST(Demonstration, LoadsTheAuthorsNpyPairFromEitherFile) {
  const auto dir = test::ScratchDir();
  WriteAuthorsPair(dir, "wiping_right", 2, 60, {11.62, 10.84});
  const auto orig = LoadDemonstrations((dir / "trajectory_data_wiping_right_orig.npy").string());
  ASSERT_TRUE(orig.ok()) << orig.diagnostics()[0].message;
  ASSERT_EQ(orig.value().size(), 2u);
  const auto standard = LoadDemonstrations((dir / "trajectory_data_wiping_right.npy").string());
  ASSERT_TRUE(standard.ok()) << Render(standard.diagnostics(), "");
  for (int k = 0; k < 2; ++k) {
    const Demonstration& a = orig.value()[static_cast<std::size_t>(k)];
    const Demonstration& b = standard.value()[static_cast<std::size_t>(k)];
    EXPECT_NEAR(a.duration, k == 0 ? 11.62 : 10.84, 1e-5);
    EXPECT_NEAR(b.duration, a.duration, 1e-9);
    ASSERT_EQ(a.position.size(), 200u);  // resampled to N = 200
    ASSERT_EQ(a.orientation.size(), 200u);
    for (std::size_t i = 0; i < 200; ++i) {
      // The de-normalised standard file agrees with the metres of _orig (float32).
      EXPECT_LT((a.position[i] - b.position[i]).norm(), 1e-6);
      // Linear resampling of a smooth loop stays on it.
      EXPECT_LT((a.position[i] - Loop(static_cast<double>(i) / 199, k)).norm(), 1e-3);
      EXPECT_NEAR(a.orientation[i].norm(), 1.0, 1e-9);
      if (i > 0) {
        EXPECT_GT(a.orientation[i].dot(a.orientation[i - 1]), 0.99);  // signs repaired
      }
    }
  }
}

// rtlplan's writer of the authors' pair (what `rtlplan demos --format npy` writes): read
// back from either file, the demos are the same to float32's precision, repeated samples
// stay exactly repeated, and the records have the authors' shapes and element type.
TEST(Demonstration, WritesTheAuthorsNpyPairAsTheyPublishIt) {
  std::vector<Demonstration> demos(2);
  for (int k = 0; k < 2; ++k) {
    Demonstration& d = demos[static_cast<std::size_t>(k)];
    d.source = "loop#" + std::to_string(k);
    d.duration = k == 0 ? 11.62 : 10.84;
    for (int i = 0; i < 200; ++i) {
      d.position.push_back(Loop(i / 199.0, k));
      const Quat q = Quat(0, 1, 0, 0) * ExpMap(Vec3(0.3 * std::sin(2 * kPi * i / 199.0), 0, 0));
      d.orientation.emplace_back(q.w(), q.x(), q.y(), q.z());
    }
    d.position[120] = d.position[119];  // the arm paused: the recorder repeats its sample
  }
  const auto dir = test::ScratchDir();
  std::string why;
  ASSERT_TRUE(WriteAuthorsNpy(dir.string(), "loop", demos, &why)) << why;
  const auto arrays = ReadNpyFile((dir / "trajectory_data_loop.npy").string());
  ASSERT_TRUE(arrays.ok());
  ASSERT_EQ(arrays.value().size(), 5u);
  EXPECT_EQ(arrays.value()[0].ShapeString(), "(2, 1, 200, 7)");
  EXPECT_EQ(arrays.value()[2].ShapeString(), "(200,)");
  EXPECT_EQ(arrays.value()[3].ShapeString(), "(2, 1, 1)");
  EXPECT_EQ(arrays.value()[4].ShapeString(), "(3, 2)");
  for (const NpyArray& a : arrays.value()) EXPECT_FALSE(a.float64);
  for (const char* file : {"trajectory_data_loop_orig.npy", "trajectory_data_loop.npy"}) {
    const auto back = LoadDemonstrations((dir / file).string());
    ASSERT_TRUE(back.ok()) << file << ": " << back.diagnostics()[0].message;
    ASSERT_EQ(back.value().size(), 2u);
    for (std::size_t k = 0; k < 2; ++k) {
      const Demonstration& a = demos[k];
      const Demonstration& b = back.value()[k];
      EXPECT_NEAR(b.duration, a.duration, 1e-5);
      for (std::size_t i = 0; i < 200; ++i) {
        EXPECT_LT((b.position[i] - a.position[i]).norm(), 1e-6) << file << " " << i;
        EXPECT_LT((b.orientation[i] - a.orientation[i]).norm(), 1e-6);
      }
      if (std::string(file).ends_with("_orig.npy")) {
        EXPECT_EQ(b.position[120], b.position[119]);
      }
    }
  }
  // Nothing to write, or demos of different lengths: refused with the reason.
  EXPECT_FALSE(WriteAuthorsNpy(dir.string(), "none", {}, &why));
  EXPECT_NE(why.find("no demonstrations"), std::string::npos);
  std::vector<Demonstration> uneven = demos;
  uneven[1] = Resample(uneven[1], 150);
  EXPECT_FALSE(WriteAuthorsNpy(dir.string(), "uneven", uneven, &why));
  EXPECT_NE(why.find("differ in length"), std::string::npos);
}

TEST(Demonstration, AuthorsFilesWithProblemsAreNamed) {
  const auto dir = test::ScratchDir();
  WriteAuthorsPair(dir, "legs", 1, 20, {7.26});
  std::filesystem::remove(dir / "trajectory_data_legs.npy");
  const auto r = LoadDemonstrations((dir / "trajectory_data_legs_orig.npy").string());
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.diagnostics()[0].message.find("companion file"), std::string::npos);
  // Wrong shape of the poses record.
  NpyArray flat;
  flat.shape = {20, 7};
  flat.data.assign(140, 0.0);
  ASSERT_TRUE(WriteNpyFile((dir / "trajectory_data_flat.npy").string(), {flat}));
  const auto s = LoadDemonstrations((dir / "trajectory_data_flat.npy").string());
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.diagnostics()[0].message.find("expected poses of shape (D, 1, N, 7), got (20, 7)"),
            std::string::npos)
      << s.diagnostics()[0].message;
  // A zero quaternion (sample 5 of demo 0) is named, not normalised into NaN.
  WriteAuthorsPair(dir, "zero", 1, 20, {5.0});
  auto arrays = ReadNpyFile((dir / "trajectory_data_zero_orig.npy").string());
  ASSERT_TRUE(arrays.ok());
  std::vector<NpyArray> records = arrays.value();
  for (int c = 3; c < 7; ++c) records[0].data[static_cast<std::size_t>(5 * 7 + c)] = 0.0;
  ASSERT_TRUE(WriteNpyFile((dir / "trajectory_data_zero_orig.npy").string(), records));
  const auto z = LoadDemonstrations((dir / "trajectory_data_zero_orig.npy").string());
  ASSERT_FALSE(z.ok());
  EXPECT_NE(z.diagnostics()[0].message.find("demo 0 sample 5: the quaternion is zero"),
            std::string::npos)
      << z.diagnostics()[0].message;
}

TEST(Demonstration, CsvWithAnyColumnOrderAndUnevenTimes) {
  // Columns reordered, an extra one, times uneven: resampled onto a uniform grid.
  std::string csv = "# recorded by hand\nx,y,t,z,extra\n";
  std::vector<double> times;
  for (int i = 0; i <= 100; ++i) {
    const double s = std::pow(i / 100.0, 1.3);  // uneven
    const Vec3 p = Loop(s, 0);
    csv += std::to_string(p.x()) + "," + std::to_string(p.y()) + "," + std::to_string(8.0 * s) +
           "," + std::to_string(p.z()) + ",0\n";
  }
  const auto r = ParseCsvDemonstration(csv, "demo.csv", {.samples = 50});
  ASSERT_TRUE(r.ok()) << r.diagnostics()[0].message;
  const Demonstration& d = r.value()[0];
  EXPECT_NEAR(d.duration, 8.0, 1e-9);
  ASSERT_EQ(d.position.size(), 50u);
  for (int i = 0; i < 50; ++i) EXPECT_LT((d.position[i] - Loop(i / 49.0, 0)).norm(), 2e-3) << i;
  EXPECT_TRUE(d.orientation.empty());
  // Round trip through ToCsv, with orientation.
  Demonstration q = d;
  for (std::size_t i = 0; i < q.position.size(); ++i) q.orientation.emplace_back(0, 1, 0, 0);
  const auto back = ParseCsvDemonstration(ToCsv(q), "back.csv", {.samples = 0});
  ASSERT_TRUE(back.ok());
  EXPECT_NEAR(back.value()[0].duration, 8.0, 1e-6);
  EXPECT_LT((back.value()[0].position[17] - q.position[17]).norm(), 1e-8);
  EXPECT_EQ(back.value()[0].orientation.size(), 50u);
}

TEST(Demonstration, SamplesInMemoryAreReadLikeTheFiles) {
  // The same uneven samples as a CSV and as arrays: the same demonstration.
  std::vector<double> t;
  std::vector<Vec3> x;
  std::string csv = "t,x,y,z\n";
  for (int i = 0; i <= 80; ++i) {
    const double s = std::pow(i / 80.0, 1.2);
    t.push_back(6.0 * s);
    x.push_back(Loop(s, 0));
    csv += std::to_string(t.back()) + "," + std::to_string(x.back().x()) + "," +
           std::to_string(x.back().y()) + "," + std::to_string(x.back().z()) + "\n";
  }
  const auto a = FromSamples(t, x, {}, "array", {.samples = 40});
  const auto b = ParseCsvDemonstration(csv, "demo.csv", {.samples = 40});
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_NEAR(a.value()[0].duration, b.value()[0].duration, 1e-5);
  for (int i = 0; i < 40; ++i)
    EXPECT_LT((a.value()[0].position[i] - b.value()[0].position[i]).norm(), 1e-5) << i;
  EXPECT_EQ(a.value()[0].source, "array");
  // Mistakes name the row.
  std::vector<double> back = t;
  back[7] = back[6];
  auto r = FromSamples(back, x, {}, "array");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.diagnostics()[0].message.find("row 7: time must increase"), std::string::npos);
  std::vector<Vec3> nan = x;
  nan[3].y() = std::nan("");
  r = FromSamples(t, nan, {}, "array");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.diagnostics()[0].message.find("row 3: not a finite number"), std::string::npos);
  std::vector<Eigen::Vector4d> q(t.size(), Eigen::Vector4d(1, 0, 0, 0));
  q[5].setZero();
  r = FromSamples(t, x, q, "array");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.diagnostics()[0].message.find("row 5: the quaternion is zero"), std::string::npos);
  EXPECT_FALSE(FromSamples(std::span(t).first(10), x, {}, "array").ok());  // lengths differ
  EXPECT_FALSE(FromSamples(std::span(t).first(1), std::span(x).first(1), {}, "array").ok());
  EXPECT_FALSE(FromSamples(t, x, {}, "array", {.samples = 1}).ok());
  const std::vector<Vec3> still(t.size(), Vec3(0.4, 0, 0.1));
  r = FromSamples(t, still, {}, "array");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.diagnostics()[0].message.find("does not move"), std::string::npos);
}

TEST(Demonstration, MalformedCsvReportsLineAndColumn) {
  struct Case {
    std::string text;
    int line, column;
    std::string expect;
  };
  const std::vector<Case> cases = {
      {"t,x,y\n0,1,2\n", 1, 1, "no column 'z'"},
      {"t,x,y,z\n0,0,0,0\n1,0,abc,0\n", 3, 5, "expected a finite number for 'y', got 'abc'"},
      {"t,x,y,z\n0,0,0,0\n0,1,1,1\n", 3, 1, "time must increase"},
      {"t,x,y,z\n0,0,0,0\n1,0,0\n", 3, 1, "expected 4 fields"},
      {"t,x,y,z,qw,qx\n0,0,0,0,1,0\n", 1, 1, "not all four"},
      {"t,x,y,z\n0,0,0,0\n", 1, 1, "at least 2 samples"},
      {"", 1, 1, "empty file"},
  };
  for (const Case& c : cases) {
    const auto r = ParseCsvDemonstration(c.text, "bad.csv");
    ASSERT_FALSE(r.ok()) << c.expect;
    const Diagnostic& d = r.diagnostics()[0];
    EXPECT_EQ(d.location.line, c.line) << c.expect;
    EXPECT_EQ(d.location.column, c.column) << c.expect;
    EXPECT_NE(d.message.find(c.expect), std::string::npos) << d.message;
  }
}

TEST(Demonstration, DrawingsBecomeDemosOnAPlane) {
  std::string text = "\nNew trajectory\n";
  for (int i = 0; i <= 80; ++i) {
    const double phi = 2 * kPi * i / 80;
    text += std::to_string(static_cast<int>(500 + 100 * std::cos(phi))) + " " +
            std::to_string(static_cast<int>(-400 + 100 * std::sin(phi))) + "\n";
  }
  text += "New trajectory\n";
  for (int i = 0; i <= 40; ++i) text += std::to_string(400 + 5 * i) + " -400\n";
  DemoOptions o;
  o.samples = 100;
  o.drawing_scale = 0.001;
  o.drawing_origin = Vec3(0.5, 0.0, 0.03);
  const auto r = ParseDrawing(text, "draw.txt", o);
  ASSERT_TRUE(r.ok()) << r.diagnostics()[0].message;
  ASSERT_EQ(r.value().size(), 2u);
  EXPECT_NEAR(r.value()[0].duration, 0.8, 1e-12);  // 80 intervals at 10 ms
  double radius = 0;
  Vec3 centre = Vec3::Zero();
  for (const Vec3& p : r.value()[0].position) centre += p / 100.0;
  for (const Vec3& p : r.value()[0].position) radius = std::max(radius, (p - centre).norm());
  EXPECT_NEAR(radius, 0.1, 0.003);  // 100 px at 1 mm/px
  for (const Vec3& p : r.value()[1].position) EXPECT_DOUBLE_EQ(p.z(), 0.03);
  const auto bad = ParseDrawing("New trajectory\n1 2\n  3 x\n", "bad.txt");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.diagnostics()[0].location.line, 3);
  EXPECT_EQ(bad.diagnostics()[0].location.column, 3);
}

}  // namespace
}  // namespace rtlplan::ds
