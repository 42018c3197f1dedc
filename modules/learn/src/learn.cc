#include "rtlplan/learn/learn.h"

#include <chrono>
#include <cmath>
#include <exception>
#include <nlohmann/json.hpp>
#include <sstream>

#include "rtlplan/core/diagnostic.h"
#include "rtlplan/ds/motion_model.h"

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

}  // namespace

std::vector<std::string> CheckLearnOptions(const LearnOptions& o) {
  std::vector<std::string> out;
  if (o.method != "node" && o.method != "fourier")
    out.push_back("unknown method '" + o.method + "' (expected node or fourier)");
  if (!Within(o.harmonics, 1, 200)) out.push_back(Range("harmonics", o.harmonics, 1, 200));
  if (!Within(o.gain, 1e-3, 1e4)) out.push_back(Range("gain", o.gain, 1e-3, 1e4));
  if (!Within(o.look_ahead, 0, 10000)) out.push_back(Range("look_ahead", o.look_ahead, 0, 10000));
  if (!Within(o.iterations, 0, 1000000))
    out.push_back(Range("iterations", o.iterations, 0, 1000000));
  if (!Within(o.max_seconds, 0.0, 1e7)) out.push_back(Range("max_seconds", o.max_seconds, 0.0, 1e7));
  if (!Within(o.batch, 1, 100000)) out.push_back(Range("batch", o.batch, 1, 100000));
  if (!Within(o.push_sigma, 0.0, 1.0)) out.push_back(Range("push_sigma", o.push_sigma, 0.0, 1.0));
  return out;
}

Result<LearnedModel> Learn(const std::vector<ds::Demonstration>& demos, const LearnOptions& o,
                           const std::function<void(const NodeProgress&)>& progress) {
  std::vector<Diagnostic> problems;
  for (std::string& m : CheckLearnOptions(o)) problems.push_back(Problem(std::move(m)));
  if (demos.empty()) problems.push_back(Problem("no demonstrations to learn from"));
  for (const ds::Demonstration& d : demos) {
    if (d.position.size() != demos.front().position.size()) {
      problems.push_back(Problem("the demonstrations differ in length (" +
                                 std::to_string(d.position.size()) + " samples in " + d.source +
                                 ", " + std::to_string(demos.front().position.size()) +
                                 " in " + demos.front().source + "): resample them alike"));
      break;
    }
  }
  if (!problems.empty()) return Result<LearnedModel>::Failure(std::move(problems));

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
  const auto start = std::chrono::steady_clock::now();
  try {
    if (o.method == "fourier") {
      FourierLearnOptions f;
      f.harmonics = o.harmonics;
      f.gain = o.gain;
      f.look_ahead = o.look_ahead;
      out.motion = std::make_shared<ds::FourierCurve>(LearnFourier(demos, f));
      training["harmonics"] = o.harmonics;
      training["gain"] = o.gain;
    } else {
      NodeTrainOptions n;
      n.seed = o.seed;
      n.max_seconds = o.max_seconds;
      n.batch = o.batch;
      n.push_sigma = o.push_sigma;
      if (o.iterations > 0) {
        // Scale the two phases of the recipe to the requested total.
        const int first = std::max(1, o.iterations * 2 / 3);
        n.phases = {{8, first, 3e-3}, {30, std::max(1, o.iterations - first), 2e-3}};
      }
      Result<NodeTrainResult> r = TrainNode(demos, n, progress);
      if (!r.ok()) return Result<LearnedModel>::Failure(r.diagnostics());
      const NodeTrainResult& t = r.value();
      out.motion = std::make_shared<ds::LearnedMotion>(
          t.mlp, duration, demos[0].position[0],
          ds::LearnedMotionOptions{.periodic = true, .look_ahead = o.look_ahead});
      training["iterations"] = t.iterations;
      training["best_iteration"] = t.best_iteration;
      training["seed"] = o.seed;
      training["batch"] = o.batch;
      training["push_sigma_m"] = o.push_sigma;
      training["recipe"] = "RK4 windows K=8 then K=30, pushes lambda 20, Adam, best checkpoint";
    }
  } catch (const std::invalid_argument& e) {
    return Result<LearnedModel>::Failure({Problem(e.what())});
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  training["seconds"] = out.seconds;

  // The report: rollouts against the demos and from pushed starts.
  out.report = EvaluateMotion(*out.motion, demos);
  nlohmann::json rmse = nlohmann::json::array();
  for (const double e : out.report.rmse) rmse.push_back(e);
  training["rmse_m"] = rmse;
  training["pushed_path_distance_mean_m"] = out.report.path_distance_mean;
  training["pushed_path_distance_max_m"] = out.report.path_distance_max;
  training["period_s"] = out.report.period;
  out.training_json = training.dump();
  return out;
}

}  // namespace rtlplan::learn
