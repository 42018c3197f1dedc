// Demonstration and model files that were accepted though wrong, or read for
// ever: .npy headers NumPy reads otherwise, values out of range, too many demos, sidecars
// whose keys repeat or disagree, files that are not files.
#include <sys/stat.h>

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>

#include "ds_test_util.h"
#include "rtlplan/ds/demonstration.h"
#include "rtlplan/ds/motion_model.h"
#include "rtlplan/ds/nominal_motion.h"
#include "rtlplan/ds/npy.h"

namespace rtlplan::ds {
namespace {

constexpr double kPi = std::numbers::pi;

// One .npy record with this header dict (padded and ended as given) and `values` doubles.
std::string Record(const std::string& dict, std::size_t values, bool newline = true) {
  return test::NpyRecord(dict, values * 8, newline);
}

std::string Message(const Result<std::vector<NpyArray>>& r) {
  return r.ok() ? "(ok)" : r.diagnostics().front().message;
}

// S13: NumPy takes the last of two `descr`s where we took the first; extra keys, a header
// without its newline and text after the dict got in.
TEST(Issue32, NpyHeadersAreReadAsNumPyWritesThem) {
  const std::string good = "{'descr': '<f8', 'fortran_order': False, 'shape': (2,), }";
  EXPECT_EQ(Message(ParseNpyStream(Record(good, 2), "m.npy")), "(ok)");
  struct Case {
    std::string dict;
    bool newline;
    std::string says;
  };
  const std::vector<Case> cases = {
      {"{'descr': '<f4', 'descr': '<f8', 'fortran_order': False, 'shape': (2,), }", true,
       "record 0 at byte 27: the header gives 'descr' twice"},
      {"{'descr': '<f8', 'fortran_order': False, 'shape': (2,), 'extra': 1, }", true,
       "unexpected key 'extra' in the header dict"},
      {good, false, "the header dict does not end with a newline"},
      {good + " junk", true, "unexpected text after the header dict"},
      {"{'descr': '<f8', 'shape': (2,), }", true, "the header has no 'fortran_order'"},
      {"{'descr': '<f8', 'fortran_order': Maybe, 'shape': (2,), }", true,
       "'fortran_order' must be True or False"},
      {"{'descr': '<f8', 'fortran_order': False, 'shape': (2, x), }", true,
       "'shape' must be a tuple of sizes"},
  };
  for (const Case& c : cases) {
    const std::string message = Message(ParseNpyStream(Record(c.dict, 2, c.newline), "m.npy"));
    EXPECT_NE(message.find(c.says), std::string::npos) << c.dict << " -> " << message;
  }
}

// The authors' pair of files, written as they are but for one thing each.
void WriteAuthors(const std::filesystem::path& path, int demos, double scale, int width,
                  bool box_inverted, bool sixth, double quaternion_norm) {
  const int n = 20;
  NpyArray poses;
  poses.shape = {demos, 1, n, width};
  poses.float64 = true;
  for (int d = 0; d < demos; ++d) {
    for (int i = 0; i < n; ++i) {
      const double phi = 2 * kPi * i / (n - 1);
      const double row[7] = {
          0.5 + 0.4 * std::cos(phi), 0.5 + 0.4 * std::sin(phi), 0.5, quaternion_norm, 0, 0, 0};
      for (int c = 0; c < width; ++c) poses.data.push_back(c < 3 ? row[c] * scale : row[c]);
    }
  }
  NpyArray vel = poses, ts, scaler, box;
  ts.shape = {n};
  for (int i = 0; i < n; ++i) ts.data.push_back(i / (n - 1.0));
  scaler.shape = {demos, 1, 1};
  scaler.data.assign(static_cast<std::size_t>(demos), 0.1);
  box.shape = {3, 2};
  box.data = {0.3, 0.6, -0.2, 0.2, 0.0, 0.1};
  if (box_inverted) std::swap(box.data[0], box.data[1]);
  std::vector<NpyArray> records = {poses, vel, ts, scaler, box};
  if (sixth) records.push_back(ts);
  ASSERT_TRUE(WriteNpyFile(path.string(), records));
}

std::string LoadError(const std::filesystem::path& path) {
  const auto r = LoadDemonstrations(path.string());
  return r.ok() ? "(ok)" : r.diagnostics().front().message;
}

TEST(Issue32, AuthorsNpyValuesAreCheckedWhereTheyAreRead) {
  const auto dir = test::ScratchDir();
  const auto path = dir / "trajectory_data_wipe.npy";
  WriteAuthors(path, 2, 1.0, 7, false, false, 1.0);
  EXPECT_EQ(LoadError(path), "(ok)");
  WriteAuthors(path, 2, 1.0, 6, false, false, 1.0);
  EXPECT_NE(LoadError(path).find("poses are 3 wide (positions) or 7"), std::string::npos);
  WriteAuthors(path, 2, 1.0, 7, true, false, 1.0);
  EXPECT_NE(LoadError(path).find("record 4 at byte"), std::string::npos);
  EXPECT_NE(LoadError(path).find("the box's x range is [0.6, 0.3]"), std::string::npos);
  WriteAuthors(path, 2, 1.0, 7, false, true, 1.0);
  EXPECT_NE(
      LoadError(path).find("expected 5 records (poses, velocities, times, 1/T, box), found 6"),
      std::string::npos);
  WriteAuthors(path, 2, 3e38, 7, false, false, 1.0);
  EXPECT_NE(LoadError(path).find("the position is more than 100 m from the robot"),
            std::string::npos);
  WriteAuthors(path, 2, 1.0, 7, false, false, 6.0);
  EXPECT_NE(LoadError(path).find("the quaternion's norm is 6, not 1"), std::string::npos);
  // H10: D = 2,000 demos.
  WriteAuthors(path, 2000, 1.0, 3, false, false, 1.0);
  EXPECT_NE(LoadError(path).find("holds 2000 demonstrations; learning takes at most 1000"),
            std::string::npos);
}

TEST(Issue32, CsvAndDrawingValuesAreCheckedAtTheirLine) {
  const auto csv = [](const std::string& row) {
    return ParseCsvDemonstration(
        "t,x,y,z,qw,qx,qy,qz\n0,0.4,0,0.02,1,0,0,0\n" + row + "\n2,0.5,0.1,0.02,1,0,0,0\n",
        "d.csv");
  };
  const auto first = [](const Result<std::vector<Demonstration>>& r) {
    return r.ok() ? std::string("(ok)") : Render(r.diagnostics().front(), "");
  };
  EXPECT_EQ(first(csv("1,0.45,0.05,0.02,1,0,0,0")), "(ok)");
  // M1, S13: a position of 1e308 (or in millimetres) is refused at its line and column.
  EXPECT_EQ(first(csv("1,1e308,0.05,0.02,1,0,0,0")),
            "d.csv:3:3: error: 'x' = 1e+308 m is out of range (at most 100 m from the robot: are "
            "the demos in metres?)\n");
  EXPECT_EQ(first(csv("1,0.45,450000,0.02,1,0,0,0")).substr(0, 20), "d.csv:3:8: error: 'y");
  // S14: a quaternion of norm 6 was normalised silently.
  EXPECT_EQ(
      first(csv("1,0.45,0.05,0.02,3,3,3,3")),
      "d.csv:3:18: error: the quaternion's norm is 6, not 1 (a unit quaternion w, x, y, z)\n");
  // H10: 100,000 drawn trajectories: refused at the 1,001st, before any is resampled.
  std::string drawing;
  for (int i = 0; i < 100000; ++i)
    drawing += "New trajectory\n" + std::to_string(i) + " 0\n" + std::to_string(i) + " 5\n";
  const auto many = ParseDrawing(drawing, "d.txt");
  ASSERT_FALSE(many.ok());
  EXPECT_EQ(many.diagnostics().front().location.line, 3001);
  EXPECT_NE(many.diagnostics().front().message.find("more than 1000 trajectories"),
            std::string::npos);
}

// S15: `harmonics` disagreeing with the coefficients, a loop index past the reference,
// keys given twice; S19, M3: paths that are not a model's.
TEST(Issue32, SidecarsThatDisagreeOrRepeatAKeyAreRefused) {
  const auto dir = test::ScratchDir();
  std::vector<Vec3> pts;
  for (int i = 0; i < 60; ++i) {
    const double phi = 2 * kPi * i / 60;
    pts.emplace_back(0.5 + 0.1 * std::cos(phi), 0.08 * std::sin(phi), 0.02);
  }
  SaveMotionModel((dir / "loop").string(), FourierCurve::Fit(pts, 9.0, {.harmonics = 4}));
  std::ifstream in(dir / "loop.json");
  const std::string good((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto error_with = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    const std::size_t at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) t.replace(at, from.size(), to);
    std::ofstream(dir / "m.json") << t;
    const auto r = LoadMotionModel((dir / "m.json").string());
    return r.ok() ? std::string("(ok)") : r.diagnostics().front().message;
  };
  EXPECT_EQ(error_with("\"harmonics\": 4", "\"harmonics\": 4"), "(ok)");
  EXPECT_EQ(error_with("\"harmonics\": 4", "\"harmonics\": 1001"),
            "'harmonics' must lie in [1, 1000] (got 1001)");
  EXPECT_EQ(error_with("\"harmonics\": 4", "\"harmonics\": 0"),
            "'harmonics' must lie in [1, 1000] (got 0)");
  EXPECT_EQ(error_with("\"harmonics\": 4", "\"harmonics\": 7"),
            "'harmonics' is 7 but 'a' and 'b' hold 5 coefficients (H + 1)");
  EXPECT_EQ(error_with("\"harmonics\": 4", "\"harmonics\": 4, \"gain\": 3, \"gain\": 4"),
            "the key 'gain' is given twice in one object");
  // A Neural ODE's loop index must be a sample of its reference.
  const LearnedMotion node(test::RandomMlp({3, 64, 64, 64, 3}, 11, 0.2f), 5.0, Vec3(0.5, 0.1, 0.2),
                           {});
  SaveMotionModel((dir / "node").string(), node);
  std::ifstream node_in(dir / "node.json");
  std::string node_text((std::istreambuf_iterator<char>(node_in)),
                        std::istreambuf_iterator<char>());
  node_text.replace(node_text.find("\"loop_index\": 0"), 15, "\"loop_index\": 1000000");
  std::ofstream(dir / "node.json") << node_text;
  const auto looped = LoadMotionModel((dir / "node.json").string());
  ASSERT_FALSE(looped.ok());
  EXPECT_NE(
      looped.diagnostics().front().message.find("'loop_index' must be a sample of the reference"),
      std::string::npos)
      << looped.diagnostics().front().message;
  // A model path with another extension (the model's plot) is not a model.
  std::string problem;
  EXPECT_EQ(ModelSidecarPath("models/wipe_left.svg", problem), "");
  EXPECT_NE(problem.find("'models/wipe_left.svg' is not a model file"), std::string::npos);
  EXPECT_EQ(ModelSidecarPath("models/wipe_left.npy", problem), "models/wipe_left.json");
  EXPECT_EQ(ModelSidecarPath("models/wipe_left", problem), "models/wipe_left.json");
  const auto svg = LoadMotionModel((dir / "loop.svg").string());
  ASSERT_FALSE(svg.ok());
  EXPECT_NE(svg.diagnostics().front().message.find("is not a model file"), std::string::npos);
  // A FIFO named as a model is said to be one (it was "does not exist"), and not opened.
  ASSERT_EQ(mkfifo((dir / "fifo.json").c_str(), 0600), 0);
  const auto fifo = LoadMotionModel((dir / "fifo.json").string());
  ASSERT_FALSE(fifo.ok());
  EXPECT_NE(fifo.diagnostics().front().message.find("a FIFO (a named pipe)"), std::string::npos);
}

}  // namespace
}  // namespace rtlplan::ds
