#pragma once
/// @file
/// Learning a nominal motion from demonstrations, whole: the method (the Neural-ODE
/// trainer of node_trainer.h, or the Fourier curve of evaluate.h), its options
/// checked, the report against the demos (evaluate.h) and the record that goes into
/// the model's sidecar (motion_model.h). `rtlplan learn` and the Python package's
/// `rtlplan.learn` are both this call.
/// Allocates: yes.  Throws: no (std::bad_alloc aside): bad options and demos that
/// cannot be learned from are diagnostics.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "rtlplan/core/result.h"
#include "rtlplan/ds/demonstration.h"
#include "rtlplan/ds/nominal_motion.h"
#include "rtlplan/learn/evaluate.h"
#include "rtlplan/learn/node_trainer.h"

namespace rtlplan::learn {

/// The default of LearnOptions::max_work.
inline constexpr std::uint64_t kDefaultLearnWork = 400000;

struct LearnOptions {
  std::string method = "fourier";  ///< "fourier" or "node" (needs libtorch)
  // fourier
  /// H, 1 to 200; 0: chosen with the smoothing by held-out error (ChooseFourierOrder,
  /// up to 60 and a quarter of the samples per period), and reported.
  int harmonics = 0;
  double gain = 20.0;  ///< k, 1/s, in [1e-3, 1e4]
  // both: the target look-ahead L of the reference, 0 to 10,000 samples
  int look_ahead = 0;
  // node
  int iterations = 0;          ///< 0: the recipe's (node_trainer.h); at most 1,000,000
  double max_seconds = 0;      ///< stop training early after this long (0: no limit)
  std::function<bool()> stop;  ///< node: asked after every iteration; true stops early
  std::uint64_t seed = 0;
  int batch = 200;           ///< 1 to 100,000
  double push_sigma = 0.01;  ///< m, in [0, 1]
  /// What the demos were read from, for the record (empty: each demo's source).
  std::vector<std::string> demo_files;
  // What a good fit is (FitProblems): one-period RMSE at most `max_rmse` m against every
  // demo, the rolled-out period within `max_period_error` of the demos' (relative), and
  // no pushed start diverging. Each in [1e-6, 1] (m; a fraction).
  double max_rmse = 0.010;
  double max_period_error = 0.02;
  /// How a demo that is an open stroke (OpenStroke) is learned. "auto" and "once" (what a
  /// one-way demonstration shows) make the stroke run once and come to rest at its end (a
  /// ds::StrokeMotion on the demos' mean path, with `gain` as its pull; judged by
  /// EvaluateStroke against the stroke, in its duration), whatever the method, with a note;
  /// "there-and-back" learns the cycle that runs the stroke, then back lifted by `lift`
  /// (ThereAndBack; period 2T), for a spec that needs the motion periodic, with a note, and
  /// judges that cycle in its period 2T; "loop" closes it as it is (its end jumps back to
  /// its start), with a warning. Closed demos are learned as they are.
  std::string stroke = "auto";
  double lift = 0.03;  ///< m, in [0.005, 0.5]
  /// "position", or "full": learn the demos' orientation too (they must all hold
  /// quaternions): a Fourier loop's orientation series, or a stroke's orientation per
  /// point, pulled with `orientation_gain` (k_R, 1/s, in [1e-3, 1e3]). The Neural-ODE
  /// trainer is position only: a full-pose network trained elsewhere comes in through
  /// ImportNode.
  std::string pose = "position";
  double orientation_gain = 5.0;
  /// A good full-pose fit: the one-period orientation RMSE at most this, rad, in [1e-6, 3].
  double max_orientation_rmse = 0.05;
  /// The work learning and judging may take, in LearnWork's steps (`--max-work`): a
  /// bound on time that does not depend on the machine. The fit and the report roll the
  /// motion out along every sample of every demo, each step as costly as the curve's
  /// harmonics: 400,000 is about ten seconds of one core; the defaults (one demo of 200
  /// samples, 20 harmonics) need 16,800. A Neural ODE's training is bounded by its
  /// iterations besides.
  std::uint64_t max_work = kDefaultLearnWork;
};

/// The steps of work learning `demos` demonstrations of `samples` samples takes (see
/// LearnOptions::max_work): demos × samples × (64 + harmonics for a Fourier curve).
std::uint64_t LearnWork(std::size_t demos, std::size_t samples, const LearnOptions& options);

/// Whether a demo is an open stroke: its end lies more than 2 cm and more than a fifth
/// of its path's length from its start. `gap` and `length` (m) are set either way.
bool OpenStroke(const ds::Demonstration& demo, double* gap = nullptr, double* length = nullptr);

/// The demo, then the demo backwards lifted along +z (up to `lift` m mid-way, smoothly
/// from and to the ends): one period of the there-and-back cycle (2T), resampled to the
/// demo's sample count. (A field cannot run the same points both ways.)
ds::Demonstration ThereAndBack(const ds::Demonstration& demo, double lift = 0.03);

/// The moving-average window (odd, in samples, 5 to 15) that predicts each sample of a
/// stroke's path best from the others in its window but its two neighbours (held out
/// with it: a demo resampled to more samples than it had interpolates them from it),
/// over the samples every window spans whole: the stroke run once follows the path
/// averaged so. 1 (no average) for fewer than 17 samples. `tried`, when not null, gets
/// each window with its held-out RMSE (m).
int ChooseStrokeWindow(const std::vector<Vec3>& path,
                       std::vector<std::pair<int, double>>* tried = nullptr);

struct LearnedModel {
  std::string method;
  std::shared_ptr<ds::NominalMotion> motion;  ///< a LearnedMotion, FourierCurve or StrokeMotion
  MotionReport report;                        ///< the motion against its demos
  std::string training_json;  ///< the sidecar's "training" object (ds::SaveMotionModel)
  double seconds = 0;         ///< wall time of the fit or the training
  /// What the caller should know: demos given twice (learned from once) and, from
  /// FitProblems, a bad fit. Empty when all is well.
  std::vector<std::string> warnings;
  bool bad_fit = false;  ///< FitProblems found something
  /// How the demos were taken (an open stroke learned there and back, a loop closed) and
  /// how the model's order was chosen.
  std::vector<std::string> notes;
  FourierOrder order;  ///< a Fourier loop's order (harmonics 0 for other methods)
  /// The demos judged against, as recorded: given twice, once; a stroke learned there and
  /// back, that cycle.
  std::vector<ds::Demonstration> demos;
};

/// A Neural-ODE motion trained elsewhere, made usable (docs/formats.md §4): `weights`
/// holds a 3 → … → 3 tanh MLP giving dx/ds as W0, b0, …, Wk, bk float records (an
/// authors' `.eqx` file, or rtlplan's `.npy`); `demo` is the demonstration it was
/// trained on: T is its duration and the reference is the RK4 rollout of the field from
/// its first point. Judged against `demo` as a learned motion is (`options`: the
/// look-ahead and the limits of a good fit). A full-pose network (7 → 6: [p, q] to
/// [v, ω], the authors' cooking models) needs a demo with quaternions: its reference is
/// the rollout of the pose from the demo's first pose.
Result<LearnedModel> ImportNode(const std::string& weights, const ds::Demonstration& demo,
                                const LearnOptions& options = {});

/// A motion (e.g. read from its files) judged against demos: the report, and the
/// warnings of FitProblems.
struct Evaluation {
  MotionReport report;
  std::vector<std::string> warnings;
  bool bad_fit = false;
};
Result<Evaluation> EvaluateModel(const ds::NominalMotion& motion,
                                 const std::vector<ds::Demonstration>& demos,
                                 const LearnOptions& options = {});

/// The report's failings against the options' limits, one sentence each (empty: a good fit).
std::vector<std::string> FitProblems(const MotionReport& report, const LearnOptions& options);

/// Index pairs (i, j), i < j, of demos that are the same demonstration: equal duration and
/// samples within 1 µm of each other (e.g. both files of the authors' `.npy` pair).
std::vector<std::pair<std::size_t, std::size_t>> DuplicateDemos(
    const std::vector<ds::Demonstration>& demos);

/// The options' mistakes, one message each (empty when they are fine).
std::vector<std::string> CheckLearnOptions(const LearnOptions& options);

/// Learns a periodic motion from demos resampled to a common length. Refused before any
/// work: more than ds::kMaxDemos demos, a look-ahead not below the demos' sample count,
/// more work than `max_work`.
Result<LearnedModel> Learn(const std::vector<ds::Demonstration>& demos, const LearnOptions& options,
                           const std::function<void(const NodeProgress&)>& progress = {});

}  // namespace rtlplan::learn
