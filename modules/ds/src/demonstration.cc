#include "rtlplan/ds/demonstration.h"

#include "rtlplan/core/file.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "rtlplan/core/error.h"
#include "rtlplan/ds/npy.h"

namespace rtlplan::ds {

namespace {

using Demos = Result<std::vector<Demonstration>>;

Diagnostic Error(std::string_view source, int line, int column, std::string message,
                 int length = 1) {
  Diagnostic d;
  d.source = std::string(source);
  d.location = {line, column};
  d.length = std::max(1, length);
  d.message = std::move(message);
  return d;
}

std::string Number(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

bool ReadText(const std::string& path, std::string& text, std::vector<Diagnostic>& diags) {
  return ReadFileBounded(path, std::size_t{64} << 20, text, diags, "the demonstration file");
}

// Lines of a text with their 1-based numbers, '\r' stripped.
struct Line {
  std::string_view text;
  int number;
};
std::vector<Line> Lines(std::string_view text) {
  std::vector<Line> out;
  int number = 1;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    out.push_back({line, number++});
    if (end == text.size()) break;
    start = end + 1;
  }
  return out;
}

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

bool ParseNumber(std::string_view s, double& v) {
  s = Trim(s);
  if (s.empty()) return false;
  if (s.front() == '+') s.remove_prefix(1);
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && end == s.data() + s.size() && std::isfinite(v);
}

// Why `q` is not a unit quaternion (within kQuaternionNormTolerance), or "".
std::string QuaternionProblem(const Eigen::Vector4d& q) {
  if (!(q.norm() > 1e-6)) return "the quaternion is zero";
  if (std::abs(q.norm() - 1.0) > kQuaternionNormTolerance)
    return "the quaternion's norm is " + Number(q.norm()) +
           ", not 1 (a unit quaternion w, x, y, z)";
  return "";
}

// The 1-based column where field `index` (0-based, comma-separated) of a line starts.
int FieldColumn(std::string_view line, int index) {
  std::size_t at = 0;
  for (int k = 0; k < index; ++k) {
    const std::size_t comma = line.find(',', at);
    if (comma == std::string_view::npos) return 1;
    at = comma + 1;
  }
  return static_cast<int>(at) + 1;
}

// Keeps quaternion signs continuous: each sample in the hemisphere of the previous.
void AlignHemispheres(std::vector<Eigen::Vector4d>& q) {
  for (std::size_t i = 1; i < q.size(); ++i) {
    if (q[i].dot(q[i - 1]) < 0.0) q[i] = -q[i];
  }
}

// Resampled; a demonstration that does not move (or lasts no time) has nothing to
// learn from and is refused by name.
Demos Finish(std::vector<Demonstration> demos, const DemoOptions& options) {
  std::vector<Diagnostic> problems;
  for (const Demonstration& d : demos) {
    double length = 0;
    for (std::size_t i = 1; i < d.position.size(); ++i)
      length += (d.position[i] - d.position[i - 1]).norm();
    if (!(d.duration > 1e-3) || !std::isfinite(d.duration)) {
      problems.push_back(
          Error(d.source, 0, 0,
                "the demonstration lasts no time (" + std::to_string(d.duration) + " s)"));
    } else if (!(length >= 1e-3)) {
      problems.push_back(Error(d.source, 0, 0,
                               "the demonstration does not move (its path is " +
                                   std::to_string(length * 1e3) + " mm long): nothing to learn"));
    }
  }
  if (!problems.empty()) return Demos::Failure(std::move(problems));
  if (options.samples > 0) {
    for (Demonstration& d : demos) d = Resample(d, options.samples);
  }
  return demos;
}

// The authors' npy pair (docs/formats.md §2).
Demos LoadAuthorsNpy(const std::string& path, const DemoOptions& options) {
  Result<std::vector<NpyArray>> read = ReadNpyFile(path);
  if (!read.ok()) return Demos::Failure(read.diagnostics());
  const std::vector<NpyArray>& arrays = read.value();
  const std::string name = std::filesystem::path(path).filename().string();
  const bool orig = name.size() > 9 && name.ends_with("_orig.npy");
  auto fail = [&](const std::string& where, const std::string& what) {
    return Demos::Failure({Error(path, 0, 0, where + ": " + what)});
  };
  // Poses: record 0, (D, S, N, 7) (or (D, S, N, >= 3): positions only).
  const NpyArray& poses = arrays[0];
  if (poses.shape.size() != 4 || poses.shape[3] < 3 || poses.shape[2] < 2 || poses.shape[0] < 1 ||
      poses.shape[1] < 1)
    return fail("record 0 at byte 0",
                "expected poses of shape (D, 1, N, 7), got " + poses.ShapeString());
  const auto d_count = poses.shape[0] * poses.shape[1];
  const auto n = poses.shape[2], width = poses.shape[3];
  if (width != 3 && width != 7)
    return fail("record 0 at byte 0",
                "poses are 3 wide (positions) or 7 (positions and w-first quaternions), got " +
                    poses.ShapeString());
  if (static_cast<std::size_t>(d_count) > kMaxDemos)
    return fail("record 0 at byte 0", "holds " + std::to_string(d_count) +
                                          " demonstrations; learning takes at most " +
                                          std::to_string(kMaxDemos));
  // Durations: 1/T in record 3 of the standard file (this one, or the companion).
  std::vector<NpyArray> companion_store;
  const std::vector<NpyArray>* standard = &arrays;
  std::string standard_name = path;
  if (orig) {
    standard_name = path.substr(0, path.size() - 9) + ".npy";
    Result<std::vector<NpyArray>> c = ReadNpyFile(standard_name);
    if (!c.ok()) {
      return Demos::Failure(
          {Error(path, 0, 0,
                 "the durations T are in the companion file " + standard_name +
                     ", which could not be read: " +
                     (c.diagnostics().empty() ? "" : c.diagnostics()[0].message))});
    }
    companion_store = std::move(c).value();
    standard = &companion_store;
  }
  if (standard->size() != 5)
    return Demos::Failure({Error(standard_name, 0, 0,
                                 "expected 5 records (poses, velocities, times, 1/T, box), found " +
                                     std::to_string(standard->size()))});
  const NpyArray& scaler = (*standard)[3];
  if (scaler.size() != d_count)
    return Demos::Failure({Error(standard_name, 0, 0,
                                 "record 3 at byte " + std::to_string(scaler.offset) +
                                     ": expected one 1/T per demo (" + std::to_string(d_count) +
                                     "), got shape " + scaler.ShapeString())});
  const NpyArray* box = nullptr;
  if (!orig) {
    if (arrays.size() < 5 || arrays[4].shape != std::vector<std::int64_t>{3, 2})
      return fail("record 4", "expected the (3, 2) min-max box of the normalised positions");
    box = &arrays[4];
    for (int a = 0; a < 3; ++a) {
      const double lo = box->data[static_cast<std::size_t>(2 * a)],
                   hi = box->data[static_cast<std::size_t>(2 * a + 1)];
      if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo <= hi) ||
          std::abs(lo) > kMaxCoordinate || std::abs(hi) > kMaxCoordinate)
        return fail("record 4 at byte " + std::to_string(box->offset),
                    std::string("the box's ") + "xyz"[a] + " range is [" + Number(lo) + ", " +
                        Number(hi) + "]: a minimum at most its maximum, within ±" +
                        Number(kMaxCoordinate) + " m");
    }
  }
  std::vector<Demonstration> demos;
  for (std::int64_t d = 0; d < d_count; ++d) {
    Demonstration demo;
    demo.source = path + "#" + std::to_string(d);
    const double inv_t = scaler.data[static_cast<std::size_t>(d)];
    if (!(inv_t > 0.0) || !std::isfinite(inv_t))
      return Demos::Failure({Error(standard_name, 0, 0,
                                   "record 3 at byte " + std::to_string(scaler.offset) + ": demo " +
                                       std::to_string(d) + " has 1/T = " + Number(inv_t) +
                                       ", expected a positive number")});
    demo.duration = 1.0 / inv_t;
    for (std::int64_t i = 0; i < n; ++i) {
      const double* row = poses.data.data() + (d * n + i) * width;
      for (std::int64_t k = 0; k < width && k < 7; ++k) {
        if (!std::isfinite(row[k]))
          return fail("record 0 at byte 0", "demo " + std::to_string(d) + " sample " +
                                                std::to_string(i) + " is not finite");
      }
      Vec3 p(row[0], row[1], row[2]);
      if (box) {
        for (int a = 0; a < 3; ++a) {
          const double lo = box->data[static_cast<std::size_t>(2 * a)],
                       hi = box->data[static_cast<std::size_t>(2 * a + 1)];
          p[a] = lo + p[a] * (hi - lo);
        }
      }
      const std::size_t byte = poses.data_offset + static_cast<std::size_t>((d * n + i) * width) *
                                                       (poses.float64 ? 8 : 4);
      if (!(p.cwiseAbs().maxCoeff() <= kMaxCoordinate))
        return fail("record 0 at byte " + std::to_string(byte),
                    "demo " + std::to_string(d) + " sample " + std::to_string(i) +
                        ": the position is more than " + Number(kMaxCoordinate) +
                        " m from the robot (are the demos in metres?)");
      demo.position.push_back(p);
      if (width >= 7) {
        const Eigen::Vector4d q(row[3], row[4], row[5], row[6]);
        if (const std::string wrong = QuaternionProblem(q); !wrong.empty())
          return fail("record 0 at byte " + std::to_string(byte),
                      "demo " + std::to_string(d) + " sample " + std::to_string(i) + ": " + wrong);
        demo.orientation.push_back(q.normalized());
      }
    }
    AlignHemispheres(demo.orientation);
    demos.push_back(std::move(demo));
  }
  return Finish(std::move(demos), options);
}

// Timed samples (t increasing) onto a uniform time grid of `options.samples` points
// (all of them when 0), then checked and kept as a demonstration.
Demos Uniform(const std::vector<double>& times, Demonstration demo, const DemoOptions& options) {
  demo.duration = times.back() - times.front();
  // Non-uniform samples: interpolate onto a uniform time grid first.
  Demonstration uniform;
  uniform.source = demo.source;
  uniform.duration = demo.duration;
  const int m = static_cast<int>(times.size());
  const int n = options.samples > 0 ? options.samples : m;
  std::size_t k = 0;
  for (int i = 0; i < n; ++i) {
    const double t = times.front() + demo.duration * i / (n - 1);
    while (k + 2 < times.size() && times[k + 1] < t) ++k;
    const double w = std::clamp((t - times[k]) / (times[k + 1] - times[k]), 0.0, 1.0);
    uniform.position.push_back((1 - w) * demo.position[k] + w * demo.position[k + 1]);
    if (!demo.orientation.empty()) {
      Eigen::Vector4d b = demo.orientation[k + 1];
      if (b.dot(demo.orientation[k]) < 0) b = -b;
      uniform.orientation.push_back(((1 - w) * demo.orientation[k] + w * b).normalized());
    }
  }
  AlignHemispheres(uniform.orientation);
  DemoOptions keep = options;
  keep.samples = 0;  // resampled above
  return Finish(std::vector<Demonstration>{std::move(uniform)}, keep);
}

}  // namespace

Demonstration Resample(const Demonstration& demo, int n) {
  const int m = static_cast<int>(demo.position.size());
  RTLPLAN_THROW_UNLESS(n >= 2 && m >= 2, n, m);
  if (n == m) return demo;
  Demonstration out;
  out.source = demo.source;
  out.duration = demo.duration;
  const bool quats = demo.orientation.size() == demo.position.size();
  for (int i = 0; i < n; ++i) {
    const double s = static_cast<double>(i) * (m - 1) / (n - 1);
    const int k = std::min(static_cast<int>(s), m - 2);
    const double w = s - k;
    out.position.push_back((1 - w) * demo.position[k] + w * demo.position[k + 1]);
    if (quats) {
      Eigen::Vector4d b = demo.orientation[k + 1];
      if (b.dot(demo.orientation[k]) < 0) b = -b;
      out.orientation.push_back(((1 - w) * demo.orientation[k] + w * b).normalized());
    }
  }
  AlignHemispheres(out.orientation);
  return out;
}

Result<std::vector<Demonstration>> ParseCsvDemonstration(std::string_view text,
                                                         std::string_view source,
                                                         const DemoOptions& options) {
  std::vector<Diagnostic> errors;
  const std::vector<Line> lines = Lines(text);
  // Header: the first line that is neither empty nor a comment.
  std::size_t at = 0;
  while (at < lines.size() && (Trim(lines[at].text).empty() || Trim(lines[at].text)[0] == '#'))
    ++at;
  if (at == lines.size())
    return Demos::Failure({Error(source, 1, 1, "empty file: expected a header 't,x,y,z'")});
  const Line& header = lines[at];
  const char* names[] = {"t", "x", "y", "z", "qw", "qx", "qy", "qz"};
  int column_of[8] = {-1, -1, -1, -1, -1, -1, -1, -1};
  int columns = 0;
  {
    std::size_t start = 0;
    while (true) {
      const std::size_t comma = header.text.find(',', start);
      const std::string_view field = Trim(header.text.substr(
          start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
      for (int k = 0; k < 8; ++k) {
        if (field == names[k]) {
          if (column_of[k] >= 0) {
            errors.push_back(Error(source, header.number, static_cast<int>(start) + 1,
                                   "column '" + std::string(field) + "' appears twice",
                                   static_cast<int>(field.size())));
          }
          column_of[k] = columns;
        }
      }
      ++columns;
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
  }
  for (int k = 0; k < 4; ++k) {
    if (column_of[k] < 0)
      errors.push_back(Error(source, header.number, 1,
                             std::string("the header has no column '") + names[k] +
                                 "' (expected t,x,y,z[,qw,qx,qy,qz])",
                             static_cast<int>(header.text.size())));
  }
  const int quat_columns =
      (column_of[4] >= 0) + (column_of[5] >= 0) + (column_of[6] >= 0) + (column_of[7] >= 0);
  if (quat_columns != 0 && quat_columns != 4)
    errors.push_back(Error(source, header.number, 1,
                           "the header names some of qw,qx,qy,qz but not all four",
                           static_cast<int>(header.text.size())));
  if (!errors.empty()) return Demos::Failure(errors);
  // Rows.
  Demonstration demo;
  demo.source = std::string(source);
  std::vector<double> times;
  for (std::size_t li = at + 1; li < lines.size(); ++li) {
    const Line& line = lines[li];
    if (Trim(line.text).empty() || Trim(line.text)[0] == '#') continue;
    double values[8] = {0, 0, 0, 0, 1, 0, 0, 0};
    int col = 0;
    std::size_t start = 0;
    bool bad = false;
    while (true) {
      const std::size_t comma = line.text.find(',', start);
      const std::string_view field = line.text.substr(
          start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
      for (int k = 0; k < 8; ++k) {
        if (column_of[k] != col) continue;
        if (!ParseNumber(field, values[k])) {
          errors.push_back(Error(source, line.number, static_cast<int>(start) + 1,
                                 "expected a finite number for '" + std::string(names[k]) +
                                     "', got '" + std::string(Trim(field)) + "'",
                                 static_cast<int>(field.size())));
          bad = true;
        }
      }
      ++col;
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    if (col != columns) {
      errors.push_back(Error(source, line.number, 1,
                             "expected " + std::to_string(columns) +
                                 " fields as in the header, got " + std::to_string(col),
                             static_cast<int>(line.text.size())));
      bad = true;
    }
    if (bad) continue;
    if (!times.empty() && !(values[0] > times.back())) {
      errors.push_back(
          Error(source, line.number, 1,
                "time must increase: " + Number(values[0]) + " after " + Number(times.back())));
      continue;
    }
    // Metres near the robot, unit quaternions: anything else is a mistake in the file.
    bool out_of_range = false;
    for (int k = 1; k <= 3; ++k) {
      if (std::abs(values[k]) > kMaxCoordinate) {
        errors.push_back(Error(source, line.number, FieldColumn(line.text, column_of[k]),
                               std::string("'") + names[k] + "' = " + Number(values[k]) +
                                   " m is out of range (at most " + Number(kMaxCoordinate) +
                                   " m from the robot: are the demos in metres?)"));
        out_of_range = true;
      }
    }
    if (out_of_range) continue;
    times.push_back(values[0]);
    demo.position.emplace_back(values[1], values[2], values[3]);
    if (quat_columns == 4) {
      Eigen::Vector4d q(values[4], values[5], values[6], values[7]);
      if (const std::string wrong = QuaternionProblem(q); !wrong.empty()) {
        errors.push_back(Error(source, line.number, FieldColumn(line.text, column_of[4]), wrong));
        continue;
      }
      demo.orientation.push_back(q.normalized());
    }
  }
  if (!errors.empty()) return Demos::Failure(errors);
  if (times.size() < 2)
    return Demos::Failure(
        {Error(source, header.number, 1,
               "a demonstration needs at least 2 samples, found " + std::to_string(times.size()))});
  return Uniform(times, std::move(demo), options);
}

Result<std::vector<Demonstration>> FromSamples(std::span<const double> t,
                                               std::span<const Vec3> position,
                                               std::span<const Eigen::Vector4d> orientation,
                                               std::string_view source,
                                               const DemoOptions& options) {
  if (options.samples != 0 && (options.samples < 2 || options.samples > kMaxDemoSamples)) {
    return Demos::Failure({Error(source, 0, 0,
                                 "resampling to " + std::to_string(options.samples) +
                                     " samples: use 2 to " + std::to_string(kMaxDemoSamples))});
  }
  if (position.size() != t.size() || (!orientation.empty() && orientation.size() != t.size()))
    return Demos::Failure(
        {Error(source, 0, 0,
               "the times, positions and orientations differ in length (" +
                   std::to_string(t.size()) + ", " + std::to_string(position.size()) + ", " +
                   std::to_string(orientation.size()) + ")")});
  if (t.size() < 2 || t.size() > kMaxDemoRows)
    return Demos::Failure({Error(source, 0, 0,
                                 "a demonstration has 2 to " + std::to_string(kMaxDemoRows) +
                                     " samples, got " + std::to_string(t.size()))});
  std::vector<Diagnostic> errors;
  Demonstration demo;
  demo.source = std::string(source);
  std::vector<double> times;
  for (std::size_t i = 0; i < t.size() && errors.size() < 20; ++i) {
    const std::string row = "row " + std::to_string(i);
    if (!std::isfinite(t[i]) || !position[i].allFinite() ||
        (!orientation.empty() && !orientation[i].allFinite())) {
      errors.push_back(Error(source, 0, 0, row + ": not a finite number"));
      continue;
    }
    if (!times.empty() && !(t[i] > times.back())) {
      errors.push_back(
          Error(source, 0, 0,
                row + ": time must increase: " + Number(t[i]) + " after " + Number(times.back())));
      continue;
    }
    if (!orientation.empty()) {
      if (!(orientation[i].norm() > 1e-6)) {
        errors.push_back(Error(source, 0, 0, row + ": the quaternion is zero"));
        continue;
      }
      demo.orientation.push_back(orientation[i].normalized());
    }
    times.push_back(t[i]);
    demo.position.push_back(position[i]);
  }
  if (!errors.empty()) return Demos::Failure(std::move(errors));
  return Uniform(times, std::move(demo), options);
}

Result<std::vector<Demonstration>> ParseDrawing(std::string_view text, std::string_view source,
                                                const DemoOptions& options) {
  std::vector<Diagnostic> errors;
  std::vector<std::vector<Eigen::Vector2d>> strokes;
  int stroke_line = 0;
  for (const Line& line : Lines(text)) {
    const std::string_view t = Trim(line.text);
    if (t.empty() || t[0] == '#') continue;
    if (t == "New trajectory") {
      if (strokes.size() == kMaxDemos) {
        errors.push_back(Error(source, line.number, 1,
                               "more than " + std::to_string(kMaxDemos) +
                                   " trajectories in one file (learning takes at most " +
                                   std::to_string(kMaxDemos) + " demonstrations)",
                               static_cast<int>(t.size())));
        break;
      }
      strokes.emplace_back();
      stroke_line = line.number;
      continue;
    }
    // "u v": two numbers separated by blanks (or a comma).
    const std::size_t split = t.find_first_of(" \t,");
    double u = 0, v = 0;
    const int column = static_cast<int>(t.data() - line.text.data()) + 1;
    std::string_view rest = split == std::string_view::npos ? "" : Trim(t.substr(split + 1));
    if (!rest.empty() && rest.front() == ',') rest = Trim(rest.substr(1));
    if (split == std::string_view::npos || !ParseNumber(t.substr(0, split), u) ||
        !ParseNumber(rest, v)) {
      errors.push_back(
          Error(source, line.number, column,
                "expected 'New trajectory' or two numbers 'u v', got '" + std::string(t) + "'",
                static_cast<int>(t.size())));
      continue;
    }
    if (strokes.empty()) {
      strokes.emplace_back();  // points before any header: one implicit demo
      stroke_line = line.number;
    }
    if (!(std::abs(u) <= 1e6 && std::abs(v) <= 1e6)) {
      errors.push_back(Error(source, line.number, column,
                             "a drawing's point is in pixels, at most 1000000 from the origin, "
                             "got '" +
                                 std::string(t) + "'",
                             static_cast<int>(t.size())));
      continue;
    }
    strokes.back().emplace_back(u, v);
  }
  if (!errors.empty()) return Demos::Failure(errors);
  std::erase_if(strokes, [](const auto& s) { return s.empty(); });
  if (strokes.empty())
    return Demos::Failure({Error(source, 1, 1, "no trajectory found (expected 'u v' lines)")});
  for (const auto& s : strokes) {
    if (s.size() < 2)
      return Demos::Failure(
          {Error(source, stroke_line, 1,
                 "a trajectory needs at least 2 points, found " + std::to_string(s.size()))});
  }
  // Centre on the mean of all points; screen v grows downwards in the prior work's
  // files (negative values), which the plane keeps as is.
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  std::size_t count = 0;
  for (const auto& s : strokes) {
    for (const auto& p : s) mean += p;
    count += s.size();
  }
  mean /= static_cast<double>(count);
  std::vector<Demonstration> demos;
  for (std::size_t k = 0; k < strokes.size(); ++k) {
    Demonstration d;
    d.source = std::string(source) + "#" + std::to_string(k);
    d.duration = options.drawing_sample_time * static_cast<double>(strokes[k].size() - 1);
    for (const auto& p : strokes[k]) {
      const Eigen::Vector2d q = (p - mean) * options.drawing_scale;
      d.position.push_back(options.drawing_origin + Vec3(q.x(), q.y(), 0.0));
    }
    demos.push_back(std::move(d));
  }
  return Finish(std::move(demos), options);
}

Result<std::vector<Demonstration>> LoadDemonstrations(const std::string& path,
                                                      const DemoOptions& options) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (options.samples != 0 && (options.samples < 2 || options.samples > kMaxDemoSamples)) {
    return Demos::Failure({Error(path, 0, 0,
                                 "resampling to " + std::to_string(options.samples) +
                                     " samples: use 2 to " + std::to_string(kMaxDemoSamples))});
  }
  if (ext == ".npy" || ext == ".eqx") return LoadAuthorsNpy(path, options);
  std::string text;
  std::vector<Diagnostic> read;
  if (!ReadText(path, text, read)) return Demos::Failure(std::move(read));
  if (ext == ".csv") return ParseCsvDemonstration(text, path, options);
  if (ext == ".txt") return ParseDrawing(text, path, options);
  return Demos::Failure({Error(
      path, 0, 0, "unknown demonstration format '" + ext + "' (expected .npy, .csv or .txt)")});
}

std::string ToCsv(const Demonstration& demo) {
  std::ostringstream out;
  out.precision(9);
  const bool q = demo.orientation.size() == demo.position.size() && !demo.orientation.empty();
  out << "t,x,y,z" << (q ? ",qw,qx,qy,qz" : "") << "\n";
  const std::size_t n = demo.position.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double t =
        n > 1 ? demo.duration * static_cast<double>(i) / static_cast<double>(n - 1) : 0;
    const Vec3& p = demo.position[i];
    out << t << "," << p.x() << "," << p.y() << "," << p.z();
    if (q) {
      const Eigen::Vector4d& r = demo.orientation[i];
      out << "," << r[0] << "," << r[1] << "," << r[2] << "," << r[3];
    }
    out << "\n";
  }
  return out.str();
}

bool WriteAuthorsNpy(const std::string& dir, const std::string& task,
                     const std::vector<Demonstration>& demos, std::string* error) {
  auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  if (demos.empty()) return fail("no demonstrations to write");
  const std::size_t n = demos.front().position.size();
  for (const Demonstration& d : demos) {
    if (d.position.size() != n || n < 2)
      return fail("the demonstrations differ in length or have fewer than 2 samples");
    if (!(d.duration > 0)) return fail(d.source + " lasts no time");
  }
  const auto count = static_cast<std::int64_t>(demos.size()),
             samples = static_cast<std::int64_t>(n);
  // The box of the raw positions over every demo, per axis.
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (const Demonstration& d : demos) {
    for (const Vec3& p : d.position) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  const Vec3 span = (hi - lo).cwiseMax(Vec3::Constant(1e-9));
  NpyArray raw{{count, 1, samples, 7}, {}}, normalised = raw, velocity = raw,
                                            normalised_velocity = raw;
  for (const Demonstration& d : demos) {
    const double dt = d.duration / static_cast<double>(n - 1);
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3& p = d.position[i];
      const Eigen::Vector4d q =
          d.orientation.size() == n ? d.orientation[i] : Eigen::Vector4d(0.0, 1.0, 0.0, 0.0);
      const std::size_t a = i == 0 ? 0 : i - 1, b = i + 1 < n ? i + 1 : n - 1;
      const Vec3 v = (d.position[b] - d.position[a]) / (static_cast<double>(b - a) * dt);
      for (int k = 0; k < 3; ++k) {
        raw.data.push_back(p[k]);
        normalised.data.push_back((p[k] - lo[k]) / span[k]);
        velocity.data.push_back(v[k]);
        normalised_velocity.data.push_back(v[k] * d.duration / span[k]);
      }
      for (int k = 0; k < 4; ++k) {
        raw.data.push_back(q[k]);
        normalised.data.push_back(q[k]);
        velocity.data.push_back(0.0);
        normalised_velocity.data.push_back(0.0);
      }
    }
  }
  NpyArray times{{samples}, {}}, inverse{{count, 1, 1}, {}}, box{{3, 2}, {}};
  for (std::size_t i = 0; i < n; ++i)
    times.data.push_back(static_cast<double>(i) / static_cast<double>(n - 1));
  for (const Demonstration& d : demos) inverse.data.push_back(1.0 / d.duration);
  for (int k = 0; k < 3; ++k) {
    box.data.push_back(lo[k]);
    box.data.push_back(hi[k]);
  }
  const std::filesystem::path base = std::filesystem::path(dir) / ("trajectory_data_" + task);
  std::string why;
  if (!WriteNpyFile(base.string() + ".npy", {normalised, normalised_velocity, times, inverse, box},
                    &why) ||
      !WriteNpyFile(base.string() + "_orig.npy", {raw, velocity}, &why))
    return fail(why);
  return true;
}

}  // namespace rtlplan::ds
