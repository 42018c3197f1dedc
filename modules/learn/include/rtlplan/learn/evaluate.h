#pragma once
/// @file
/// Learning a periodic nominal motion without a network (docs/learning.md §7: a
/// Fourier curve with a phase), and judging any learned motion against its
/// demonstrations the way docs/learning.md §3 describes:
///
/// - RMSE of a one-period rollout of the field from each demo's first point against
///   that demo, time-aligned (sample i at t = i/(N−1)·T of the model);
/// - the distance to the demo path (the closed polylines of the demos) over the last
///   of several periods rolled out from starts pushed off the path at random phases:
///   the test of an attracting cycle; its mean and worst over the starts;
/// - the period of the rolled-out cycle, from returns to the start point's
///   neighbourhood.
/// An SVG shows the demos, the rollouts and a slice of the vector field.
/// Allocates: yes.  Throws: std::invalid_argument on empty demos or bad options.
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "rtlplan/ds/demonstration.h"
#include "rtlplan/ds/nominal_motion.h"
#include "rtlplan/plot/figure.h"

namespace rtlplan::learn {

struct FourierLearnOptions {
  /// H; 0: chosen with the smoothing by held-out error (ChooseFourierOrder), up to
  /// `max_harmonics`.
  int harmonics = 0;
  /// λ, the penalty λ Σ k⁴ (|a_k|² + |b_k|²) on the mean squared residual, with a given
  /// H (negative: 0); chosen with H when H is.
  double smoothing = -1.0;
  int max_harmonics = 60;  ///< the bound of the choice (also at most a quarter of the samples)
  double gain = 20.0;      ///< k, 1/s
  int look_ahead = 0;      ///< samples, for target selection
  /// Each demo's first sample is held: the part of its residual along the curve weighs
  /// this many samples' (its part across the path as one; the whole residual when a
  /// start held along the path alone still lies nearest to another phase, as a start
  /// beside a slow bend does), so that a rollout from it starts in phase: a point a
  /// fraction of a millimetre off a slow stretch of the curve would otherwise start a
  /// sample or more early or late, and stay so. Held along the path only, a loop whose
  /// end misses its start by a few centimetres across the path is met half-way at its
  /// seam. 1: not held.
  double start_weight = 200.0;
  /// Lay every demo onto the first in phase before fitting (demos that start at different
  /// points of the loop); off, each demo's phase starts at 0.
  bool align_phases = true;
  /// Fit the demos' orientation too (every demo must hold quaternions), with pull k_R.
  bool full_pose = false;
  double orientation_gain = 5.0;
};

/// How a Fourier curve's order came about: given, or chosen by ChooseFourierOrder.
struct FourierOrder {
  int harmonics = 0;      ///< H
  double smoothing = 0;   ///< λ
  bool chosen = false;    ///< by held-out error (false: given)
  double held_out = 0;    ///< m: the choice's RMSE on the samples held out
  int folds = 0;          ///< stretches held out in turn
  int max_harmonics = 0;  ///< the largest H tried
  /// Every H tried, with its best smoothing's held-out RMSE (m).
  std::vector<std::pair<int, double>> tried;
  /// Every (H, λ) tried, the least held-out RMSE first.
  struct Candidate {
    int harmonics = 0;
    double smoothing = 0;
    double held_out = 0;  ///< m
  };
  std::vector<Candidate> ranked;
  /// Better candidates passed over because their curve folds back on itself (a slow
  /// stretch fitted with a wiggle, where the closest phase jumps): LearnFourier takes
  /// the best whose curve's points all lie nearest to their own phase.
  int folded = 0;
};

/// The order (H and λ) of the Fourier curve through `points` at `phases` (rad) with
/// `weights` that predicts held-out points best: the phases are cut into `folds`
/// stretches of equal length, each left out in turn and predicted by the curve fitted
/// to the rest (every demo's stretch at once, so a stretch is a true hole in the
/// loop); H from 2 to `max_harmonics` (bounded by a quarter of the points), λ from 0 to
/// 1e-5 (the penalty λ Σ k⁴ (|a_k|² + |b_k|²) on the mean squared residual). The least
/// held-out RMSE wins; `ranked` holds them all. Points whose `scored` is false (when
/// given, one per point) are fitted but not scored (LearnFourier: a fold's length either
/// side of a seam where a demo's end misses its start by more than 5 mm, a jump no curve
/// predicts).
/// @throws std::invalid_argument on mismatched sizes, fewer than 12 points, folds < 2.
FourierOrder ChooseFourierOrder(std::span<const double> phases, std::span<const Vec3> points,
                                std::span<const double> weights, int max_harmonics, int folds = 40,
                                const std::vector<bool>& scored = {});

/// One curve through all demos (each one period, phases uniform in its own time and,
/// with `align_phases`, shifted to lie on the first demo's), with period the mean of
/// their durations, each demo's start held (`start_weight`); its order given, or the
/// best held-out one (ChooseFourierOrder) whose curve does not fold back on itself
/// (`order`, when not null, says which).
/// @throws std::invalid_argument with no demos or too few samples for H.
ds::FourierCurve LearnFourier(const std::vector<ds::Demonstration>& demos,
                              const FourierLearnOptions& options = {},
                              FourierOrder* order = nullptr);

struct EvaluateOptions {
  double perturbation = 0.03;  ///< m, push off the path for the cycle test
  int starts = 12;             ///< pushed starts, at random phases
  int periods = 5;             ///< periods rolled out from each
  int steps_per_sample = 4;    ///< RK4 steps per demo sample interval
  std::uint64_t seed = 1;
};

struct MotionReport {
  std::vector<double> rmse;       ///< m, per demo
  double path_distance_mean = 0;  ///< m, mean over starts of the last period's worst distance
  double path_distance_max = 0;   ///< m, worst over starts
  int diverged = 0;               ///< starts that ended more than 10 cm from the path
  double period = 0;       ///< s, of the rolled-out cycle (0 if not found); a stroke's duration
  bool open = false;       ///< a stroke run once (EvaluateStroke)
  double end_error = 0;    ///< m, a stroke: worst distance to its end after `periods` strokes' time
  double demo_period = 0;  ///< s, the demos' mean duration
  /// rad, per demo: a full-pose motion's one-period (one-stroke) orientation RMSE, the
  /// pose rolled out from the demo's first pose (empty for a position-only motion).
  std::vector<double> orientation_rmse;
  // For the plot:
  std::vector<std::vector<Vec3>> one_period;  ///< rollout from each demo's start
  std::vector<std::vector<Vec3>> perturbed;   ///< last period of each pushed start
};

/// Rolls the field out (RK4, real time) and measures it against the demos.
MotionReport EvaluateMotion(const ds::NominalMotion& motion,
                            const std::vector<ds::Demonstration>& demos,
                            const EvaluateOptions& options = {});

/// A stroke run once (ds::StrokeMotion) against its demos: the RMSE of one stroke from
/// each demo's start, time-aligned; from those starts and from starts pushed off the
/// stroke, the distance to the demos' mean end after `periods` strokes' time
/// (end_error: the worst; path_distance_*: the pushed starts'; diverged: beyond 10 cm).
MotionReport EvaluateStroke(const ds::NominalMotion& motion,
                            const std::vector<ds::Demonstration>& demos,
                            const EvaluateOptions& options = {});

/// The phase, in periods ∈ [0, 1), by which `b` lags `a`: b at phase φ + shift is
/// nearest a at φ, over a grid of `grid` phases (least squares). Both are closed periods.
double PhaseShift(const ds::Demonstration& a, const ds::Demonstration& b, int grid = 256);

/// Distance from x to the closed polylines of the demos, m.
double DistanceToDemos(const Vec3& x, const std::vector<ds::Demonstration>& demos) noexcept;

/// Demos (grey), one-period rollouts (blue), the pushed starts' last periods
/// (orange), and field arrows on a slice through the path's mean, projected on the
/// plane of the two axes along which the demos spread most.
std::string PlotSvg(const ds::NominalMotion& motion, const std::vector<ds::Demonstration>& demos,
                    const MotionReport& report, const std::string& title);

/// The same plot as a figure (rtlplan/plot/figure.h), `width_in` wide, for SVG or PDF.
plot::Figure PlotFigure(const ds::NominalMotion& motion,
                        const std::vector<ds::Demonstration>& demos, const MotionReport& report,
                        const std::string& title, double width_in = 7.0);

/// The report as a few lines of text (mm, s).
std::string FormatReport(const MotionReport& report);

}  // namespace rtlplan::learn
