#include "rtlplan/learn/learn.h"

#include "rtlplan/core/budget.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <iomanip>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "rtlplan/core/diagnostic.h"
#include "rtlplan/core/error.h"
#include "rtlplan/ds/motion_model.h"
#include "rtlplan/ds/npy.h"

namespace rtlplan::learn {

namespace {

Diagnostic Problem(std::string message) {
  Diagnostic d;
  d.source = "learn";
  d.message = std::move(message);
  return d;
}

template <class T>
bool Within(T v, T lo, T hi) {
  if constexpr (std::is_floating_point_v<T>) {
    if (!std::isfinite(v)) return false;
  }
  return v >= lo && v <= hi;
}

template <class T>
std::string Range(const char* name, T v, T lo, T hi) {
  std::ostringstream s;
  s << name << " must lie in [" << lo << ", " << hi << "], got " << v;
  return s.str();
}

// An open stroke is run once (the default) rather than learned as a cycle.
bool RunsOnce(const LearnOptions& o) { return o.stroke == "once" || o.stroke == "auto"; }

// x averaged over the `window` samples centred on each (fewer near the ends, which stay
// put), quaternions in the hemisphere of the first demo's sample there.
std::vector<Vec3> MovingAverage(const std::vector<Vec3>& x, int window) {
  const auto n = static_cast<std::ptrdiff_t>(x.size());
  std::vector<Vec3> out(x.size());
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const std::ptrdiff_t h = std::min<std::ptrdiff_t>({window / 2, i, n - 1 - i});
    Vec3 sum = Vec3::Zero();
    for (std::ptrdiff_t j = i - h; j <= i + h; ++j) sum += x[static_cast<std::size_t>(j)];
    out[static_cast<std::size_t>(i)] = sum / static_cast<double>(2 * h + 1);
  }
  return out;
}

// The path without its tangles: where the arm barely moved (at rest at a start or an
// end, paused), tremor and sensor noise make the samples step back and forth, and a
// field of position alone cannot keep time there (a stroke's closest point runs in
// circles, a loop's curve folds). Every run of samples where a step turns back on the
// one before (or does not move) is replaced by the straight line between the samples
// around it, uniform in time, until none is left; the ends stay put. (A sharp reversal
// at speed loses its tip sample, a millimetre or two: a field of position alone cannot
// run back along the way it came anyway.)
std::vector<Vec3> Untangle(std::vector<Vec3> p) {
  const std::size_t n = p.size();
  if (n < 3) return p;
  for (int pass = 0; pass < 50; ++pass) {
    std::vector<bool> turned(n, false);
    bool any = false;
    for (std::size_t j = 1; j + 1 < n; ++j) {
      if (!((p[j + 1] - p[j]).dot(p[j] - p[j - 1]) > 0.0)) turned[j] = any = true;
    }
    if (!any) break;
    for (std::size_t j = 1; j + 1 < n;) {
      if (!turned[j]) {
        ++j;
        continue;
      }
      std::size_t last = j;  // runs two samples apart are one
      while (last + 2 < n && (turned[last + 1] || (last + 2 < n - 1 && turned[last + 2])))
        last += turned[last + 1] ? 1 : 2;
      const std::size_t a = j - 1, b = std::min(n - 1, last + 1);
      for (std::size_t i = a + 1; i < b; ++i)
        p[i] = p[a] + (p[b] - p[a]) * (static_cast<double>(i - a) / static_cast<double>(b - a));
      j = b + 1;
    }
  }
  return p;
}

// Every `step`-th of n items, the first and the last kept (uniform in time still).
template <class T>
std::vector<T> Fewer(std::vector<T> x, std::size_t m) {
  const std::size_t n = x.size();
  if (n <= m) return x;
  std::vector<T> out;
  for (std::size_t i = 0; i < m; ++i) out.push_back(x[(i * (n - 1) + (m - 1) / 2) / (m - 1)]);
  return out;
}

// A stroke run once from the demos (one length): their mean path, averaged over the
// window ChooseStrokeWindow picks, and with pose full their mean orientation averaged
// alike.
std::shared_ptr<ds::NominalMotion> StrokeFromDemos(const std::vector<ds::Demonstration>& demos,
                                                   const LearnOptions& o, double duration,
                                                   int& window) {
  const std::size_t n = demos.front().position.size();
  std::vector<Vec3> mean(n, Vec3::Zero());
  for (const auto& d : demos)
    for (std::size_t i = 0; i < n; ++i)
      mean[i] += d.position[i] / static_cast<double>(demos.size());
  window = ChooseStrokeWindow(mean);
  std::vector<Vec3> path =
      Fewer(Untangle(MovingAverage(mean, window)), ds::StrokeMotion::kMaxPoints);
  if (o.pose != "full")
    return std::make_shared<ds::StrokeMotion>(std::move(path), duration, o.gain, o.look_ahead);
  // The demos' orientations per sample, each in the hemisphere of the first demo's, summed
  // over the same window and normalised.
  std::vector<Quat> turn(n);
  const auto count = static_cast<std::ptrdiff_t>(n);
  for (std::ptrdiff_t i = 0; i < count; ++i) {
    const std::ptrdiff_t h = std::min<std::ptrdiff_t>({window / 2, i, count - 1 - i});
    const Eigen::Vector4d& ref = demos.front().orientation[static_cast<std::size_t>(i)];
    Eigen::Vector4d sum = Eigen::Vector4d::Zero();
    for (const auto& d : demos)
      for (std::ptrdiff_t j = i - h; j <= i + h; ++j) {
        const Eigen::Vector4d& q = d.orientation[static_cast<std::size_t>(j)];
        sum += q.dot(ref) < 0 ? Eigen::Vector4d(-q) : q;
      }
    const Eigen::Vector4d m = sum.normalized();
    turn[static_cast<std::size_t>(i)] = Quat(m[0], m[1], m[2], m[3]);
  }
  return std::make_shared<ds::StrokeMotion>(std::move(path),
                                            Fewer(std::move(turn), ds::StrokeMotion::kMaxPoints),
                                            duration, o.gain, o.orientation_gain, o.look_ahead);
}

// Every rollout figure of the report is a number (a NaN model is not a bad fit: it is
// no model).
bool Finite(const MotionReport& r) {
  for (const double e : r.rmse)
    if (!std::isfinite(e)) return false;
  return !r.rmse.empty();
}

}  // namespace

std::vector<std::string> CheckLearnOptions(const LearnOptions& o) {
  std::vector<std::string> out;
  if (o.method != "node" && o.method != "fourier")
    out.push_back("unknown method '" + o.method + "' (expected node or fourier)");
  if (!Within(o.harmonics, 0, 200)) out.push_back(Range("harmonics", o.harmonics, 0, 200));
  if (!Within(o.gain, 1e-3, 1e4)) out.push_back(Range("gain", o.gain, 1e-3, 1e4));
  if (!Within(o.look_ahead, 0, 10000)) out.push_back(Range("look_ahead", o.look_ahead, 0, 10000));
  if (!Within(o.iterations, 0, 1000000))
    out.push_back(Range("iterations", o.iterations, 0, 1000000));
  if (!Within(o.max_seconds, 0.0, 1e7))
    out.push_back(Range("max_seconds", o.max_seconds, 0.0, 1e7));
  if (!Within(o.batch, 1, 100000)) out.push_back(Range("batch", o.batch, 1, 100000));
  if (!Within(o.push_sigma, 0.0, 1.0)) out.push_back(Range("push_sigma", o.push_sigma, 0.0, 1.0));
  if (o.stroke != "auto" && o.stroke != "there-and-back" && o.stroke != "loop" &&
      o.stroke != "once")
    out.push_back("unknown stroke '" + o.stroke +
                  "' (expected auto, there-and-back, once or loop)");
  if (!Within(o.lift, 0.005, 0.5)) out.push_back(Range("lift", o.lift, 0.005, 0.5));
  if (!Within(o.max_rmse, 1e-6, 1.0)) out.push_back(Range("max_rmse", o.max_rmse, 1e-6, 1.0));
  if (!Within(o.max_period_error, 1e-6, 1.0))
    out.push_back(Range("max_period_error", o.max_period_error, 1e-6, 1.0));
  if (o.pose != "position" && o.pose != "full")
    out.push_back("unknown pose '" + o.pose + "' (expected position or full)");
  if (!Within(o.orientation_gain, 1e-3, 1e3))
    out.push_back(Range("orientation_gain", o.orientation_gain, 1e-3, 1e3));
  if (!Within(o.max_orientation_rmse, 1e-6, 3.0))
    out.push_back(Range("max_orientation_rmse", o.max_orientation_rmse, 1e-6, 3.0));
  if (o.max_work < 1) out.push_back("max_work must be at least 1");
  return out;
}

std::vector<std::string> FitProblems(const MotionReport& r, const LearnOptions& o) {
  std::vector<std::string> out;
  auto mm = [](double m) {
    std::ostringstream s;
    s.setf(std::ios::fixed);
    s.precision(2);
    s << m * 1e3 << " mm";
    return s.str();
  };
  for (std::size_t i = 0; i < r.rmse.size(); ++i) {
    if (!(r.rmse[i] <= o.max_rmse))
      out.push_back("a bad fit: the one-period RMSE against demo " + std::to_string(i) + " is " +
                    mm(r.rmse[i]) + " (at most " + mm(o.max_rmse) + " is a good fit)");
  }
  for (std::size_t i = 0; i < r.orientation_rmse.size(); ++i) {
    if (!(r.orientation_rmse[i] <= o.max_orientation_rmse)) {
      std::ostringstream s;
      s << "a bad fit: the orientation RMSE against demo " << i << " is " << r.orientation_rmse[i]
        << " rad (at most " << o.max_orientation_rmse << " rad is a good fit)";
      out.push_back(s.str());
    }
  }
  if (r.open) {
    if (!(r.end_error <= o.max_rmse))
      out.push_back("a bad fit: the stroke does not come to rest at its end (" + mm(r.end_error) +
                    " from it at the worst; at most " + mm(o.max_rmse) + " is a good fit)");
  } else if (!(r.period > 0)) {
    out.push_back("a bad fit: the rollout does not come back to its start (no period found)");
  } else if (!(std::abs(r.period - r.demo_period) <= o.max_period_error * r.demo_period)) {
    std::ostringstream s;
    s.setf(std::ios::fixed);
    s.precision(1);
    s << "a bad fit: the rolled-out period is " << 100 * (r.period / r.demo_period - 1)
      << " % off the demos' (at most " << 100 * o.max_period_error << " % is a good fit)";
    out.push_back(s.str());
  }
  if (r.diverged > 0)
    out.push_back("a bad fit: " + std::to_string(r.diverged) + " of " +
                  std::to_string(r.perturbed.size()) +
                  " pushed starts diverged (ended more than 10 cm from the demos' path)");
  return out;
}

bool OpenStroke(const ds::Demonstration& d, double* gap_out, double* length_out) {
  double length = 0;
  for (std::size_t i = 1; i < d.position.size(); ++i)
    length += (d.position[i] - d.position[i - 1]).norm();
  const double gap = d.position.empty() ? 0.0 : (d.position.back() - d.position.front()).norm();
  if (gap_out) *gap_out = gap;
  if (length_out) *length_out = length;
  return gap > 0.02 && gap > 0.2 * length;
}

ds::Demonstration ThereAndBack(const ds::Demonstration& d, double lift) {
  ds::Demonstration out;
  out.source = d.source;
  out.duration = 2 * d.duration;
  const std::size_t n = d.position.size();
  out.position = d.position;
  // Back over the stroke lifted by `lift` along +z, rising and settling smoothly: a
  // field cannot run the same points both ways.
  for (std::size_t i = n - 1; i-- > 0;) {
    const double s = static_cast<double>(n - 1 - i) / static_cast<double>(n - 1);  // 0 → 1
    const double rise = std::sin(std::numbers::pi * s);
    out.position.push_back(d.position[i] + Vec3(0, 0, lift * rise));
  }
  if (!d.orientation.empty()) {
    out.orientation = d.orientation;
    for (std::size_t i = n - 1; i-- > 0;) out.orientation.push_back(d.orientation[i]);
  }
  return n >= 2 ? ds::Resample(out, static_cast<int>(n)) : out;
}

int ChooseStrokeWindow(const std::vector<Vec3>& path, std::vector<std::pair<int, double>>* tried) {
  constexpr int kWidest = 15;
  const auto n = static_cast<std::ptrdiff_t>(path.size());
  if (n < kWidest + 2) return 1;
  int best = 1;
  double best_error = std::numeric_limits<double>::infinity();
  for (int w = 5; w <= kWidest; w += 2) {
    // Each sample against the mean of the others in its window but its two neighbours
    // (which a demo resampled to more samples than it had interpolates from it), over
    // the samples every window spans whole.
    const std::ptrdiff_t h = w / 2;
    double sum = 0;
    std::ptrdiff_t count = 0;
    for (std::ptrdiff_t i = kWidest / 2; i < n - kWidest / 2; ++i, ++count) {
      Vec3 others = Vec3::Zero();
      for (std::ptrdiff_t j = 2; j <= h; ++j)
        others += path[static_cast<std::size_t>(i - j)] + path[static_cast<std::size_t>(i + j)];
      sum += (path[static_cast<std::size_t>(i)] - others / static_cast<double>(2 * (h - 1)))
                 .squaredNorm();
    }
    const double rmse = std::sqrt(sum / static_cast<double>(count));
    if (tried) tried->emplace_back(w, rmse);
    if (rmse < best_error) {
      best_error = rmse;
      best = w;
    }
  }
  return best;
}

std::vector<std::pair<std::size_t, std::size_t>> DuplicateDemos(
    const std::vector<ds::Demonstration>& demos) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  for (std::size_t i = 0; i < demos.size(); ++i) {
    for (std::size_t j = i + 1; j < demos.size(); ++j) {
      const ds::Demonstration &a = demos[i], &b = demos[j];
      if (a.position.size() != b.position.size() ||
          !(std::abs(a.duration - b.duration) <= 1e-6 * std::max(1.0, a.duration)))
        continue;
      bool same = true;
      for (std::size_t k = 0; k < a.position.size() && same; ++k)
        same = (a.position[k] - b.position[k]).norm() <= 1e-6;
      if (same) out.emplace_back(i, j);
    }
  }
  return out;
}

std::uint64_t LearnWork(std::size_t demos, std::size_t samples, const LearnOptions& o) {
  const std::uint64_t per_step =
      64 + (o.method == "fourier" ? static_cast<std::uint64_t>(std::max(0, o.harmonics)) : 0);
  return static_cast<std::uint64_t>(demos) * samples * per_step;
}

Result<LearnedModel> Learn(const std::vector<ds::Demonstration>& given, const LearnOptions& o,
                           const std::function<void(const NodeProgress&)>& progress) {
  // How many, before anything looks at them (finding the duplicates compares every pair).
  if (given.size() > ds::kMaxDemos)
    return Result<LearnedModel>::Failure(
        {Problem(std::to_string(given.size()) + " demonstrations: learning takes at most " +
                 std::to_string(ds::kMaxDemos))});
  // The same demonstration twice weighs it double and says nothing new: learn from one.
  std::vector<std::string> warnings;
  std::vector<ds::Demonstration> demos;
  {
    std::vector<bool> drop(given.size(), false);
    for (const auto& [i, j] : DuplicateDemos(given)) {
      if (drop[j] || drop[i]) continue;
      drop[j] = true;
      warnings.push_back(given[j].source == given[i].source
                             ? given[j].source + " is given twice: learned from once"
                             : given[j].source + " is the same demonstration as " +
                                   given[i].source + ": learned from once");
    }
    for (std::size_t i = 0; i < given.size(); ++i)
      if (!drop[i]) demos.push_back(given[i]);
  }
  // The options first: the strokes below read them.
  {
    std::vector<Diagnostic> wrong;
    for (std::string& m : CheckLearnOptions(o)) wrong.push_back(Problem(std::move(m)));
    if (!wrong.empty()) return Result<LearnedModel>::Failure(std::move(wrong));
  }
  // Open strokes: run there and back (a cycle), or closed as they are when asked. One
  // motion's demos are all strokes or all loops: mixed, their periods (2T and T) differ.
  {
    std::string open, closed;
    for (const ds::Demonstration& d : demos) {
      std::string& list = d.position.size() >= 2 && OpenStroke(d) ? open : closed;
      list += (list.empty() ? "" : ", ") + d.source;
    }
    if (!open.empty() && !closed.empty() && o.stroke != "loop")
      return Result<LearnedModel>::Failure(
          {Problem("some demos are open strokes (" + open + ") and some closed loops (" + closed +
                   "): learn them apart, or all as loops (stroke loop)")});
  }
  std::vector<std::string> notes;
  for (ds::Demonstration& d : demos) {
    double gap = 0, length = 0;
    if (d.position.size() < 2 || !OpenStroke(d, &gap, &length)) continue;
    std::ostringstream what;
    what.setf(std::ios::fixed);
    what.precision(1);
    what << d.source << " is an open stroke (its end is " << gap * 100 << " cm from its start, "
         << std::setprecision(0) << 100 * gap / length << " % of its path)";
    if (o.stroke == "loop") {
      warnings.push_back(what.str() +
                         ": learned as a closed loop, whose end jumps back to its start");
    } else if (o.stroke == "once" || o.stroke == "auto") {
      notes.push_back(what.str() +
                      ": learned as a stroke run once, which comes to rest at its end (no "
                      "network or curve is fitted: the demos' mean path is the motion; "
                      "--stroke there-and-back makes it a periodic motion)");
    } else if (o.stroke == "there-and-back") {
      d = ThereAndBack(d, o.lift);
      notes.push_back(
          what.str() + ": learned as the cycle there and back, lifted " +
          [&] {
            std::ostringstream t;
            t << o.lift * 100;
            return t.str();
          }() +
          " cm on the way back (period " +
          [&] {
            std::ostringstream t;
            t.setf(std::ios::fixed);
            t.precision(2);
            t << d.duration;
            return t.str();
          }() +
          " s); the report judges that cycle");
    }
  }
  std::vector<Diagnostic> problems;
  for (std::string& m : CheckLearnOptions(o)) problems.push_back(Problem(std::move(m)));
  if (demos.empty()) problems.push_back(Problem("no demonstrations to learn from"));
  const bool full = o.pose == "full";
  if (full) {
    for (const ds::Demonstration& d : demos) {
      if (d.orientation.size() != d.position.size())
        problems.push_back(Problem(d.source + " has no orientations: pose full needs quaternions "
                                              "in every demo (a 7-column .npy, or qw qx qy qz)"));
    }
    const bool strokes_once =
        RunsOnce(o) && std::all_of(demos.begin(), demos.end(), [](const auto& d) {
          return d.position.size() >= 3 && OpenStroke(d);
        });
    if (o.method == "node" && !strokes_once)
      problems.push_back(Problem(
          "the Neural-ODE trainer learns positions only: learn the full pose with method fourier "
          "(or stroke once), or import a full-pose network trained elsewhere (rtlplan model "
          "import)"));
  }
  for (const ds::Demonstration& d : demos) {
    if (d.position.size() != demos.front().position.size()) {
      problems.push_back(Problem("the demonstrations differ in length (" +
                                 std::to_string(d.position.size()) + " samples in " + d.source +
                                 ", " + std::to_string(demos.front().position.size()) + " in " +
                                 demos.front().source + "): resample them alike"));
      break;
    }
  }
  // What the options ask of these demos: a look-ahead within them, work within the budget.
  if (problems.empty() && !demos.empty()) {
    const std::size_t samples = demos.front().position.size();
    if (static_cast<std::size_t>(o.look_ahead) >= samples)
      problems.push_back(Problem("look_ahead " + std::to_string(o.look_ahead) +
                                 " must be smaller than the demos' " + std::to_string(samples) +
                                 " samples (the reference it looks ahead on)"));
    const std::uint64_t work = LearnWork(demos.size(), samples, o);
    if (work > o.max_work) {
      std::ostringstream m;
      m << "learning " << demos.size() << " demonstration(s) of " << samples << " samples"
        << (o.method == "fourier" ? " with " + std::to_string(o.harmonics) + " harmonics" : "")
        << " needs about " << WithSeparators(work) << " steps of work (demos x samples x (64"
        << (o.method == "fourier" ? " + harmonics" : "") << ")), more than its budget of "
        << WithSeparators(o.max_work) << " (max_work, --max-work raises it; fewer samples"
        << (o.method == "fourier" ? " or harmonics" : "") << " need less)";
      problems.push_back(Problem(m.str()));
    }
  }
  if (!problems.empty()) return Result<LearnedModel>::Failure(std::move(problems));

  // Loops whose end misses their start: the Fourier curve is fitted to them as recorded
  // (the seam is the fit's, and the fit's the least squares'); the Neural ODE learns from
  // that curve. Both are judged against the recordings.
  std::vector<ds::Demonstration> judged = demos;
  if (o.stroke != "loop") {
    for (const ds::Demonstration& d : demos) {
      if (d.position.size() < 3 || OpenStroke(d)) continue;
      const double gap = (d.position.back() - d.position.front()).norm();
      if (!(gap > 5e-3)) continue;  // recording noise, or nearly so
      std::ostringstream what;
      what.setf(std::ios::fixed);
      what.precision(1);
      what << d.source << " ends " << gap * 100
           << " cm from its start: the curve is fitted to it as recorded, its start held (the "
              "seam is where the fit misses the recording most)";
      if (o.method == "node") what << "; the network learns from that curve";
      notes.push_back(what.str());
    }
  }

  // Where the arm barely moved, the demos are learned from without their tremor's tangles.
  if (!RunsOnce(o) || !std::all_of(demos.begin(), demos.end(), [](const auto& d) {
        return d.position.size() >= 3 && OpenStroke(d);
      })) {
    for (ds::Demonstration& d : demos) d.position = Untangle(std::move(d.position));
  }

  double duration = 0;
  for (const auto& d : demos) duration += d.duration / static_cast<double>(demos.size());
  nlohmann::json training;
  training["method"] = o.method;
  if (!o.demo_files.empty()) {
    training["demos"] = o.demo_files;
  } else {
    nlohmann::json sources = nlohmann::json::array();
    for (const auto& d : demos) sources.push_back(d.source);
    training["demos"] = sources;
  }
  training["samples"] = demos.front().position.size();
  LearnedModel out;
  out.method = o.method;
  // Strokes run once: the demos' mean path (they have one length), lightly smoothed.
  const bool once = RunsOnce(o) && std::all_of(demos.begin(), demos.end(), [](const auto& d) {
                      return d.position.size() >= 3 && OpenStroke(d);
                    });
  const auto start = std::chrono::steady_clock::now();
  try {
    if (once) {
      out.method = "stroke";
      training["method"] = "stroke";
      training["gain"] = o.gain;
      int window = 0;
      out.motion = StrokeFromDemos(demos, o, duration, window);
      training["smoothing_window"] = window;
      training["smoothing_chosen_by"] = "held-out samples";
      if (full) training["orientation_gain"] = o.orientation_gain;
      notes.push_back("the stroke: the demos' mean path averaged over " + std::to_string(window) +
                      " samples, chosen by held-out error (windows of 5 to 15)");
    } else if (o.method == "fourier") {
      FourierLearnOptions f;
      f.harmonics = o.harmonics;
      f.gain = o.gain;
      f.look_ahead = o.look_ahead;
      f.full_pose = full;
      f.orientation_gain = o.orientation_gain;
      out.motion = std::make_shared<ds::FourierCurve>(LearnFourier(demos, f, &out.order));
      if (full) training["orientation_gain"] = o.orientation_gain;
      training["harmonics"] = out.order.harmonics;
      training["smoothing"] = out.order.smoothing;
      nlohmann::json order;
      order["chosen_by"] = out.order.chosen ? "held-out stretches" : "given";
      if (out.order.chosen) {
        order["folds"] = out.order.folds;
        order["max_harmonics"] = out.order.max_harmonics;
        order["held_out_rmse_m"] = out.order.held_out;
        order["passed_over_folded"] = out.order.folded;
        nlohmann::json tried = nlohmann::json::array();
        for (const auto& [h, e] : out.order.tried) tried.push_back({h, e});
        order["tried"] = tried;  // [H, held-out RMSE (m) with its best smoothing]
      }
      training["order"] = order;
      std::ostringstream what;
      what << "order: " << out.order.harmonics << " harmonics, smoothing " << std::setprecision(2)
           << out.order.smoothing;
      if (out.order.chosen) {
        what.setf(std::ios::fixed);
        what << ", chosen by held-out error (" << out.order.folds
             << " stretches left out in turn, H from 2 to " << out.order.max_harmonics
             << "; held-out RMSE " << std::setprecision(2) << out.order.held_out * 1e3 << " mm";
        if (out.order.folded > 0)
          what << "; " << out.order.folded
               << " better-scoring order(s) passed over: their curve folds back on itself";
        what << ")";
      } else {
        what << ", as given";
      }
      notes.push_back(what.str());
      training["gain"] = o.gain;
    } else {
      NodeTrainOptions n;
      n.seed = o.seed;
      n.max_seconds = o.max_seconds;
      n.batch = o.batch;
      n.push_sigma = o.push_sigma;
      n.stop = o.stop;
      n.judged = judged;  // checkpoints judged as the report judges: against the recordings
      if (o.iterations > 0) {
        // The recipe's two phases scaled to the requested total (16:1, at least one
        // shooting iteration).
        const int shooting = std::max(1, o.iterations / 17);
        n.field_iterations = o.iterations - shooting;
        n.phases = {{n.phases.back().window, shooting, n.phases.back().learning_rate}};
      }
      // The network learns from the Fourier curve through the demos (fitted as Learn's
      // Fourier method fits it: the order chosen, the starts held): a closed period, without
      // the tremor, at each demo's phases. Its checkpoints and their time scales are judged
      // against the recordings, which it does not learn from.
      FourierOrder teacher_order;
      const ds::FourierCurve teacher = LearnFourier(demos, {}, &teacher_order);
      std::vector<ds::Demonstration> taught = demos;
      for (std::size_t k = 0; k < taught.size(); ++k) {
        const double shift = k == 0 ? 0.0 : PhaseShift(demos.front(), demos[k]);
        const std::size_t m = taught[k].position.size();
        for (std::size_t i = 0; i < m; ++i)
          taught[k].position[i] = teacher.Position(
              2 * std::numbers::pi * (static_cast<double>(i) / static_cast<double>(m - 1) - shift));
      }
      training["taught_by"] = {{"method", "fourier"},
                               {"harmonics", teacher_order.harmonics},
                               {"smoothing", teacher_order.smoothing}};
      Result<NodeTrainResult> r = TrainNode(taught, n, progress);
      if (!r.ok()) return Result<LearnedModel>::Failure(r.diagnostics());
      const NodeTrainResult& t = r.value();
      out.motion = std::make_shared<ds::LearnedMotion>(
          t.mlp, duration, demos[0].position[0],
          ds::LearnedMotionOptions{.periodic = true, .look_ahead = o.look_ahead});
      training["iterations"] = t.iterations;
      training["best_iteration"] = t.best_iteration;
      training["time_scale"] = t.time_scale;
      training["seed"] = o.seed;
      training["batch"] = o.batch;
      training["push_sigma_m"] = o.push_sigma;
      training["field_iterations"] = n.field_iterations;
      training["recipe"] =
          "from the Fourier curve through the demos; the field regressed onto it (on it and "
          "pushed off it, pulled back at lambda 20, errors relative to the speed), then RK4 "
          "windows K=30; Adam; the best checkpoint against the recordings, with its time "
          "scale (the period within 0.4 %)";
    }
  } catch (const std::invalid_argument& e) {
    return Result<LearnedModel>::Failure({Problem(e.what())});
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  training["seconds"] = out.seconds;

  // The report: rollouts against the demos and from pushed starts.
  out.report = once ? EvaluateStroke(*out.motion, judged) : EvaluateMotion(*out.motion, judged);
  if (!Finite(out.report))
    return Result<LearnedModel>::Failure({Problem(
        "the learned motion is not finite (its rollouts give NaN or infinity): are the demos "
        "in metres and seconds?")});
  nlohmann::json rmse = nlohmann::json::array();
  for (const double e : out.report.rmse) rmse.push_back(e);
  training["rmse_m"] = rmse;
  if (!out.report.orientation_rmse.empty())
    training["orientation_rmse_rad"] = out.report.orientation_rmse;
  training["pushed_path_distance_mean_m"] = out.report.path_distance_mean;
  training["pushed_path_distance_max_m"] = out.report.path_distance_max;
  training["period_s"] = out.report.period;
  for (std::string& w : FitProblems(out.report, o)) {
    out.bad_fit = true;
    warnings.push_back(std::move(w));
  }
  training["warnings"] = warnings;
  training["notes"] = notes;
  out.warnings = std::move(warnings);
  out.notes = std::move(notes);
  out.demos = std::move(judged);
  out.training_json = training.dump();
  return out;
}

Result<LearnedModel> ImportNode(const std::string& weights, const ds::Demonstration& demo,
                                const LearnOptions& o) {
  std::vector<Diagnostic> problems;
  for (std::string& m : CheckLearnOptions(o)) problems.push_back(Problem(std::move(m)));
  if (!problems.empty()) return Result<LearnedModel>::Failure(std::move(problems));
  Result<std::vector<ds::NpyArray>> arrays = ds::ReadNpyFile(weights);
  if (!arrays.ok()) return Result<LearnedModel>::Failure(arrays.diagnostics());
  Result<ds::Mlp> mlp = ds::Mlp::FromArrays(arrays.value(), weights);
  if (!mlp.ok()) return Result<LearnedModel>::Failure(mlp.diagnostics());
  const int in = mlp.value().input_size(), out_size = mlp.value().output_size();
  const bool pose = in == 7 && out_size == 6;
  if (!pose && (in != 3 || out_size != 3)) {
    Diagnostic d = Problem("the network maps " + std::to_string(in) + " inputs to " +
                           std::to_string(out_size) +
                           ", expected 3 → 3 (position to dx/ds) or 7 → 6 (position and "
                           "quaternion to linear and angular velocity)");
    d.source = weights;
    return Result<LearnedModel>::Failure({d});
  }
  if (pose && demo.orientation.size() != demo.position.size()) {
    Diagnostic d = Problem(
        "a full-pose network (7 → 6) needs a demonstration with quaternions: its reference "
        "is rolled out from the demo's first pose");
    d.source = demo.source;
    return Result<LearnedModel>::Failure({d});
  }
  if (demo.position.size() < 2 || !(demo.duration > 0))
    return Result<LearnedModel>::Failure(
        {Problem("the demonstration has fewer than 2 samples or lasts no time")});
  LearnedModel m;
  m.method = "node";
  const auto start = std::chrono::steady_clock::now();
  try {
    const ds::LearnedMotionOptions lo{.periodic = true, .look_ahead = o.look_ahead};
    if (pose) {
      const Eigen::Vector4d& q0 = demo.orientation[0];
      m.motion = std::make_shared<ds::LearnedMotion>(std::move(mlp).value(), demo.duration,
                                                     demo.position[0],
                                                     Quat(q0[0], q0[1], q0[2], q0[3]), lo);
    } else {
      m.motion = std::make_shared<ds::LearnedMotion>(std::move(mlp).value(), demo.duration,
                                                     demo.position[0], lo);
    }
  } catch (const std::invalid_argument& e) {
    return Result<LearnedModel>::Failure({Problem(e.what())});
  }
  m.report = EvaluateMotion(*m.motion, {demo});
  m.demos = {demo};
  if (!Finite(m.report))
    return Result<LearnedModel>::Failure(
        {Problem("the imported motion is not finite (its rollout gives NaN or infinity): are these "
                 "weights of a position model in metres?")});
  m.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (std::string& w : FitProblems(m.report, o)) {
    m.bad_fit = true;
    m.warnings.push_back(std::move(w));
  }
  nlohmann::json training;
  training["method"] = "node";
  training["imported"] = weights;
  training["demos"] = nlohmann::json::array({demo.source});
  training["duration_from"] = demo.source;
  training["rmse_m"] = m.report.rmse;
  training["pushed_path_distance_mean_m"] = m.report.path_distance_mean;
  training["pushed_path_distance_max_m"] = m.report.path_distance_max;
  training["period_s"] = m.report.period;
  training["warnings"] = m.warnings;
  m.training_json = training.dump();
  return m;
}

Result<Evaluation> EvaluateModel(const ds::NominalMotion& motion,
                                 const std::vector<ds::Demonstration>& demos,
                                 const LearnOptions& o) {
  std::vector<Diagnostic> problems;
  for (std::string& m : CheckLearnOptions(o)) problems.push_back(Problem(std::move(m)));
  if (demos.empty()) problems.push_back(Problem("no demonstrations to judge the model against"));
  if (demos.size() > ds::kMaxDemos)
    problems.push_back(Problem(std::to_string(demos.size()) +
                               " demonstrations: a model is judged against at most " +
                               std::to_string(ds::kMaxDemos)));
  if (problems.empty()) {
    // Judging rolls the motion out along every sample of every demo: bounded like learning.
    LearnOptions as = o;
    const auto* curve = dynamic_cast<const ds::FourierCurve*>(&motion);
    as.method = curve ? "fourier" : "node";
    as.harmonics = curve ? curve->harmonics() : 0;
    std::size_t samples = 0;
    for (const ds::Demonstration& d : demos) samples = std::max(samples, d.position.size());
    const std::uint64_t work = LearnWork(demos.size(), samples, as);
    if (work > o.max_work)
      problems.push_back(Problem(
          "judging the model against " + std::to_string(demos.size()) + " demonstration(s) of " +
          std::to_string(samples) + " samples needs about " + WithSeparators(work) +
          " steps of work, more than its budget of " + WithSeparators(o.max_work) +
          " (max_work, --max-work raises it; fewer samples need less)"));
  }
  if (!problems.empty()) return Result<Evaluation>::Failure(std::move(problems));
  Evaluation e;
  e.report = dynamic_cast<const ds::StrokeMotion*>(&motion) ? EvaluateStroke(motion, demos)
                                                            : EvaluateMotion(motion, demos);
  for (std::string& w : FitProblems(e.report, o)) {
    e.bad_fit = true;
    e.warnings.push_back(std::move(w));
  }
  return e;
}

}  // namespace rtlplan::learn
