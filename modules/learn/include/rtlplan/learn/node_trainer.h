#pragma once
/// @file
/// Neural-ODE training of a nominal motion (paper §IV-B.1, its ref. [24]), with the
/// recipe of docs/learning.md §2 rather than the authors' single shooting:
///
/// - model: the authors' MLP (3 → 64 → 64 → 64 → 3, tanh, orthogonal weights)
///   wrapped as f(x) = s_out ⊙ g((x − μ) ⊘ s_in), μ and s_in the mean and spread of
///   the demo positions, s_out that of their velocities; all folded into the first
///   and last layers on export, so the exported MLP takes metres;
/// - time normalised, dx/ds = f(x), one RK4 step per demo sample (h = 1/M, M the
///   samples of one closed period: the last demo sample, equal to the first, is
///   dropped and the window wraps around);
/// - first, the field regressed onto the demos' closed curves (derivative matching, no
///   rollouts): at random phases of each demo's trigonometric interpolant (exact for the
///   Fourier curve Learn teaches from), on the curve and pushed off it by δ⊥ ~ N(0, σ²)
///   (σ = 1 cm, at most a quarter of the way to another branch and half the bend's
///   radius), f(x) = dc/ds − λδ⊥ (λ = 20 per normalised time: an attracting cycle, not
///   just a fit), each error relative to the speed there (a field of position alone sets
///   its phase by its speed: where the demo is slow, the same error lags it more);
///   Adam, 8000 iterations of 1024 points, cosine decay from 1e-2 to 1e-4;
/// - then multiple shooting over windows of K = 30 RK4 steps from a minibatch of start
///   samples of all demos, plus as many windows started off the path by a push whose
///   targets decay back as e^{−λkh} δ⊥, 500 iterations at 2e-3 (Adam, per-phase cosine
///   decay to 0.1·lr, gradient-norm clipping); the best checkpoint by one-period rollout
///   RMSE (checked every 25 iterations, from halfway through the regression on) is kept.
///   The recipe was once shooting alone, K = 8 for 1500
///   iterations then K = 30 for 750: on the regression suite's loops 10–17 mm in
///   400–500 s; the regression first reaches 1.4–8 mm in 63–66 s (docs/learning.md §9);
/// - each checkpoint with its time scale: the field times the c that keeps the cycle's
///   period within `period_tolerance` (0.4 %) of the demos' with the least one-period
///   rollout RMSE. A field of position alone sets its phase by its speed, which the
///   windows fit only locally: a speed off by 0.3 % puts a one-period rollout of a 1.9 m
///   loop 6 mm behind at its end. The checkpoints and their scales are judged against
///   `NodeTrainOptions::judged` when given (as the report judges them: Learn passes the
///   recordings, while the network learns from the Fourier curve through them), else
///   against the training demos;
/// - one thread (torch and OpenBLAS), and glibc's heap kept while training rather than
///   given back to the OS after every iteration (the recipe on one 200-sample demo, one
///   core: 72 s → 52 s, the same weights).
///
/// Needs libtorch (an optional build: `NodeTrainerAvailable()` says whether this
/// build has it). The runtime never links it: the result is a plain `ds::Mlp`.
/// Allocates: yes.  Throws: no; failures come back as diagnostics.
#include <cstdint>
#include <functional>
#include <vector>

#include "rtlplan/core/result.h"
#include "rtlplan/ds/demonstration.h"
#include "rtlplan/ds/mlp.h"

namespace rtlplan::learn {

struct NodePhase {
  int window = 8;  ///< K, RK4 steps per window
  int iterations = 1000;
  double learning_rate = 3e-3;
};

struct NodeTrainOptions {
  int width = 64;         ///< hidden units per layer
  int hidden_layers = 3;  ///< tanh layers
  /// The shooting phases, after the field regression (empty: none).
  std::vector<NodePhase> phases = {{30, 500, 2e-3}};
  /// Phase 0, field regression (derivative matching) onto the demos' closed curves before
  /// the shooting phases: iterations (0: none), points per iteration, peak learning rate.
  int field_iterations = 8000;
  int field_batch = 1024;
  double field_learning_rate = 1e-2;
  int batch = 200;           ///< start samples per iteration (plus as many pushed)
  double push_sigma = 0.01;  ///< σ, m (2 cm on one demo in docs/learning.md §2; 1 cm fits 3 closer)
  double push_decay = 20.0;  ///< λ, per normalised time
  /// Each checkpoint's time scale c keeps its cycle's period within this of the demos'
  /// (relative; the period rolled out from the first judged demo's start), the least
  /// one-period RMSE's in that range; 0, or no period found: the least RMSE's c within
  /// [0.95, 1.05].
  double period_tolerance = 0.004;
  double gradient_clip = 1.0;
  int check_every = 25;  ///< iterations between checkpoint rollouts
  std::uint64_t seed = 0;
  double max_seconds = 0.0;  ///< stop early after this long (0: no limit)
  /// Asked after every iteration when set: true stops early as max_seconds does (the
  /// best checkpoint kept), e.g. when the user pressed Ctrl-C.
  std::function<bool()> stop;
  /// What the checkpoints and their time scales are judged against: one demo per
  /// training demo, with its sample count and its first point (a one-period rollout
  /// from there). Empty: the training demos. Learn passes the demos as recorded (it
  /// trains on the Fourier curve through them), so that the checkpoints are judged as the
  /// report judges the result.
  std::vector<ds::Demonstration> judged;
};

struct NodeProgress {
  int iteration = 0, total = 0;
  /// This iteration's: m² per coordinate in the shooting windows; in the regression, the
  /// squared velocity error relative to the speed (dimensionless).
  double loss = 0;
  double best_rmse = 0;  ///< m, best checkpoint so far
  double elapsed = 0;    ///< s
};

struct NodeTrainResult {
  ds::Mlp mlp;           ///< best checkpoint, normalisation and time scale folded in
  double best_rmse = 0;  ///< m, mean over the judged demos of the one-period rollout RMSE
  int best_iteration = 0;
  double time_scale = 1;  ///< c of the best checkpoint (in `mlp`'s last layer)
  int iterations = 0;     ///< run (fewer than planned after max_seconds)
  double seconds = 0;     ///< wall time of training
  /// Mean loss of the first and last 25 shooting iterations (0 without shooting).
  double first_loss = 0, last_loss = 0;
};

/// True when this build has libtorch.
bool NodeTrainerAvailable() noexcept;

/// Trains on the demos (each one closed period, uniform in normalised time).
/// `progress` is called after every iteration (may be empty).
Result<NodeTrainResult> TrainNode(const std::vector<ds::Demonstration>& demos,
                                  const NodeTrainOptions& options,
                                  const std::function<void(const NodeProgress&)>& progress = {});

/// One-period RK4 rollout RMSE of dx/ds = mlp(x) from a demo's first point, in
/// normalised time (m). Shared by the trainer's checkpoints and its tests.
double RolloutRmse(const ds::Mlp& mlp, const ds::Demonstration& demo, int steps_per_sample = 1);

/// The period of the cycle dx/ds = mlp(x) rolled out from a demo's first point, in
/// normalised time (1: the demo's; 0 when the rollout does not come back round).
double RolloutPeriod(const ds::Mlp& mlp, const ds::Demonstration& demo, int steps_per_sample = 1);

}  // namespace rtlplan::learn
