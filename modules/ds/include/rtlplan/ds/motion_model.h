#pragma once
/// @file
/// Learned nominal motions and the files they live in.
///
/// `LearnedMotion` is the paper's Neural-ODE nominal motion (§IV-B.1): the MLP gives
/// dx/ds per normalised time s = t/T, so the field is f̂(x) = mlp(x) / T in m/s, and
/// the reference x*(s_j) is an RK4 rollout of that field from the demo's first point
/// over one period (what the authors store in `trajectory_ref_<i>.npy`, done with an
/// accurate integrator, docs/learning.md §5). It implements `NominalMotion`, so the
/// motion planner uses it exactly like a primitive.
///
/// A full-pose LearnedMotion has a 7 → … → 6 MLP (the authors' cooking models): input
/// [p, q] (q w first, taken in the hemisphere of the reference's nearest sample: the
/// network saw one sign only), output [v, ω] per normalised time, so ṗ = v/T and
/// q̇ = ½ (0, ω/T) ⊗ q with ω in the base frame. Its reference is the RK4 rollout of
/// both from the demo's first pose (the quaternion renormalised after every step).
///
/// A model on disk is two files side by side:
/// - `<name>.npy`: the MLP weights W0, b0, …, Wk, bk as float32 `.npy` records, the
///   byte layout of the authors' `.eqx` files (which therefore load too);
/// - `<name>.json`: what the runtime needs —
///   `{"format": "rtlplan-motion", "version": 1, "method": "node" | "fourier",
///     "duration": T, "activation": "tanh", "layers": [3, 64, 64, 64, 3],
///     "weights": "<name>.npy", "input_normalisation": null,
///     "reference": {"position": [[x, y, z], …], "velocity": [[…], …], "periodic": true,
///                   "look_ahead": L, "loop_index": 0,
///                   "orientation": [[w, x, y, z], …]},          (full pose only)
///     "fourier": {"harmonics": H, "gain": k, "a": [[…]], "b": [[…]],    (method fourier)
///                 "orientation": {"mean": [w, x, y, z], "gain": k_R, "a": [[…]], "b": [[…]]}},
///     "stroke": {"gain": k, "orientation_gain": k_R},                     (method stroke)
///     "training": {…}}`  (free-form: demos, recipe, figures).
/// Normalisation, when the trainer used one, is folded into the weights, so
/// `input_normalisation` is null in the files we write; a non-null one
/// (`{"mean": […], "scale": […]}`, x_in = (x − mean) / scale) is applied at load.
///
/// Loading checks every shape and refuses NaNs; errors name the file and, for the
/// JSON, the line and column.
/// Allocates: at construction and loading.  Throws: at construction only.
/// `Velocity` is real-time safe.
#include <memory>
#include <optional>
#include <string>

#include "rtlplan/core/result.h"
#include "rtlplan/ds/mlp.h"
#include "rtlplan/ds/nominal_motion.h"

namespace rtlplan::ds {

struct LearnedMotionOptions {
  int reference_samples = 200;  ///< samples of the reference rollout over one period
  int rk4_substeps = 4;         ///< RK4 steps per reference sample
  bool periodic = true;         ///< the reference wraps around (loop index 0)
  int look_ahead = 0;           ///< samples ahead of the closest one
  int loop_index = 0;           ///< where the target goes after the end (periodic)
};

class LearnedMotion final : public NominalMotion {
 public:
  /// Rolls the field out from `start` to build the reference.
  /// @throws std::invalid_argument unless the MLP is 3 → … → 3 and duration > 0.
  LearnedMotion(Mlp mlp, double duration, const Vec3& start, const LearnedMotionOptions& options);
  /// A full-pose motion rolled out from the pose (start, start_orientation).
  /// @throws std::invalid_argument unless the MLP is 7 → … → 6 and duration > 0.
  LearnedMotion(Mlp mlp, double duration, const Vec3& start, const Quat& start_orientation,
                const LearnedMotionOptions& options);
  /// With a stored reference (positions, and for a full-pose MLP one orientation per
  /// position; velocities recomputed from the field).
  LearnedMotion(Mlp mlp, double duration, std::vector<Vec3> reference,
                const LearnedMotionOptions& options, std::vector<Quat> orientations = {});

  /// A full-pose motion: v at x with the reference's orientation nearest to x.
  Vec3 Velocity(const Vec3& x) const noexcept override;
  const Reference& reference() const noexcept override { return reference_; }
  void Twist(const Vec3& x, const Quat& q, Vec3& v, Vec3& w) const noexcept override;

  /// dx/ds = mlp(x), m per normalised time (no 1/T); a full-pose motion's at the
  /// reference's orientation nearest to x.
  Vec3 NormalisedVelocity(const Vec3& x) const noexcept {
    return reference_.orientation.empty() ? mlp_.Evaluate3(x) : Vec3(Velocity(x) * duration_);
  }
  const Mlp& mlp() const noexcept { return mlp_; }
  double duration() const noexcept { return duration_; }
  const LearnedMotionOptions& options() const noexcept { return options_; }

 private:
  void FillVelocities();
  std::size_t Nearest(const Vec3& x) const noexcept;  // reference sample closest to x

  Mlp mlp_;
  double duration_;
  LearnedMotionOptions options_;
  Reference reference_;
};

/// RK4 rollout of ẋ = field(x) from x0: `steps` steps of size h, returning steps + 1
/// points (x0 first).
template <class Field>
std::vector<Vec3> Rollout(const Field& field, const Vec3& x0, double h, int steps) {
  std::vector<Vec3> out{x0};
  Vec3 x = x0;
  for (int i = 0; i < steps; ++i) {
    const Vec3 k1 = field(x), k2 = field(x + 0.5 * h * k1), k3 = field(x + 0.5 * h * k2),
               k4 = field(x + h * k3);
    x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    out.push_back(x);
  }
  return out;
}

/// A model read from disk: the motion, and what its sidecar said.
struct MotionModel {
  std::string method;                     ///< "node", "fourier" or "stroke"
  std::shared_ptr<NominalMotion> motion;  ///< a LearnedMotion, a FourierCurve or a StrokeMotion
  std::string training_json;              ///< the sidecar's "training" object, as text
};

/// The sidecar a model path names: `<name>.json` itself, the `<name>.json` next to
/// `<name>.npy` or `<name>.eqx`, or `<name>` + `.json` for a bare name. Any other extension
/// (`wipe_left.svg`, the model's plot) is not a model: "" and `problem` says so.
std::string ModelSidecarPath(const std::string& path, std::string& problem);

/// Loads `<name>.json` (or, given `<name>.npy`/`.eqx`, the sidecar next to it; see
/// ModelSidecarPath). The sidecar is refused, with the place, when its JSON repeats a key.
Result<MotionModel> LoadMotionModel(const std::string& path);

/// The stem a model is written under: `path` less a `.json` or `.npy` extension (the
/// model is `<stem>.json`, and `<stem>.npy` for a Neural ODE). SaveMotionModel, the
/// command line and Python name the files they write with it.
std::string ModelStem(const std::string& path);

/// Writes `<stem>.json` and, for a LearnedMotion, `<stem>.npy`, where `path` is
/// either name or the bare stem. `training_json` must be a JSON object (or empty).
/// @throws std::runtime_error when a file cannot be written, std::invalid_argument on
/// a motion type that has no file form.
void SaveMotionModel(const std::string& path, const NominalMotion& motion,
                     const std::string& training_json = "");

}  // namespace rtlplan::ds
