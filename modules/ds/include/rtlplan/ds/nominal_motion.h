#pragma once
/// @file
/// Nominal motions: the dynamical systems f̂(x) the motion planner tracks
/// (paper §III-C, (7): ẋ = f̂_n(t)(x) + u), with the sampled reference x*(s) that
/// target selection walks along (the prior work's Algorithm 1).
///
/// Two primitives need no learning:
/// - `LinearAttractor`: f̂(x) = −K (x − x_goal), saturated at a speed, for
///   discrete motions (reach, pick up);
/// - `FourierCurve`: a closed curve x_d(φ) = a_0 + Σ_k a_k cos kφ + b_k sin kφ with
///   a phase φ uniform in time (period T), fitted by least squares to a closed path
///   or a demonstration, and the field f̂(x) = ω x_d'(φ(x)) + k (x_d(φ(x)) − x),
///   φ(x) the phase of the closest point: a stable limit cycle by construction
///   (docs/learning.md §7). The learned models of the learning issue implement
///   the same interface.
///
/// Positions in m, velocities in m/s, times in s.
/// Allocates: at construction and fitting.  `Velocity` is real-time safe: no
/// allocation, no exception.

#include <cstddef>
#include <span>
#include <vector>

#include "rtlplan/core/math.h"

namespace rtlplan::ds {

/// The reference x*(s) of a motion, sampled: what target selection searches.
struct Reference {
  std::vector<Vec3> position;  ///< x*(s_j), m
  std::vector<Vec3> velocity;  ///< ẋ*(s_j), m/s
  bool periodic = false;       ///< wrap around at the end (else hold the last sample)
  double period = 0.0;         ///< s, for periodic references
  int look_ahead = 0;          ///< samples ahead of the closest one (docs/learning.md §4)
};

class NominalMotion {
 public:
  virtual ~NominalMotion() = default;
  /// f̂(x), m/s. Real-time safe.
  virtual Vec3 Velocity(const Vec3& x) const noexcept = 0;
  virtual const Reference& reference() const noexcept = 0;
};

/// f̂(x) = −K (x − goal), its norm capped at `max_speed`.
class LinearAttractor final : public NominalMotion {
 public:
  /// @throws std::invalid_argument unless gain > 0 and max_speed > 0.
  LinearAttractor(const Vec3& goal, double gain, double max_speed);
  Vec3 Velocity(const Vec3& x) const noexcept override;
  const Reference& reference() const noexcept override { return reference_; }
  const Vec3& goal() const noexcept { return goal_; }

 private:
  Vec3 goal_;
  double gain_, max_speed_;
  Reference reference_;
};

/// A closed curve with a phase, and its limit-cycle field.
class FourierCurve final : public NominalMotion {
 public:
  struct Options {
    int harmonics = 20;  ///< H
    double gain = 20.0;  ///< k, 1/s: pull towards the curve
    int reference_samples = 200;
    int search_samples = 256;  ///< grid for the closest-phase search
    int look_ahead = 0;
  };

  /// Fits the curve to points of one period, uniform in time, of duration `period`.
  /// @throws std::invalid_argument with fewer than 2H+1 points or period <= 0.
  static FourierCurve Fit(std::span<const Vec3> points, double period, const Options& options);
  /// Fits to points at given phases (radians), e.g. several demonstrations at once.
  /// @throws std::invalid_argument with fewer than 2H+1 points or mismatched sizes.
  static FourierCurve FitPhased(std::span<const double> phases, std::span<const Vec3> points,
                                double period, const Options& options);
  /// A curve from its coefficients: a[0] the mean, a[k], b[k] for k = 1..H.
  FourierCurve(std::vector<Vec3> a, std::vector<Vec3> b, double period, const Options& options);

  Vec3 Velocity(const Vec3& x) const noexcept override;
  const Reference& reference() const noexcept override { return reference_; }

  Vec3 Position(double phase) const noexcept;    ///< x_d(φ)
  Vec3 Derivative(double phase) const noexcept;  ///< dx_d/dφ
  /// Phase of the closest point of the curve (grid search, then Newton steps).
  double ClosestPhase(const Vec3& x) const noexcept;
  double period() const noexcept { return period_; }
  int harmonics() const noexcept { return static_cast<int>(b_.size()) - 1; }
  const std::vector<Vec3>& cosine_coefficients() const noexcept { return a_; }  ///< a_0..a_H
  const std::vector<Vec3>& sine_coefficients() const noexcept { return b_; }    ///< b_0 (0)..b_H
  const Options& options() const noexcept { return options_; }

 private:
  // x_d and its first two phase derivatives at once: one sin/cos, then the
  // angle-addition recurrence for the harmonics.
  void Evaluate(double phase, Vec3& p, Vec3& d1, Vec3& d2) const noexcept;

  std::vector<Vec3> a_, b_;  // index 0..H (b_[0] unused)
  double period_, omega_;
  Options options_;
  std::vector<Vec3> grid_;  // x_d at search_samples phases
  Reference reference_;
};

/// An open stroke run once (a wipe across, a stroke along a back): the stroke's path
/// x*(s_j), samples uniform in time over its duration T, with the velocities of that
/// path (central differences; at rest at the end), and the field
///     f̂(x) = ẋ*(s) + k (x*(s) − x),  s the closest point of the path's polyline to x,
/// taken `look_ahead` samples further, never past the end. It runs the stroke at the
/// demonstration's pace and comes to rest at its end: at the end ẋ* = 0 and the pull
/// k (x*_end − x) is all that is left. The reference is not periodic.
class StrokeMotion final : public NominalMotion {
 public:
  /// The most points a stroke has: `Velocity` is a pass over them (2,000: a few µs).
  static constexpr std::size_t kMaxPoints = 2000;
  /// @throws std::invalid_argument with fewer than 3 or more than kMaxPoints points, a point that
  /// is not finite, duration <= 0, gain <= 0 or look_ahead < 0.
  StrokeMotion(std::vector<Vec3> points, double duration, double gain, int look_ahead = 0);

  /// Real-time safe: a pass over the path's segments.
  Vec3 Velocity(const Vec3& x) const noexcept override;
  const Reference& reference() const noexcept override { return reference_; }

  double duration() const noexcept { return duration_; }
  double gain() const noexcept { return gain_; }
  const Vec3& end() const noexcept { return reference_.position.back(); }

 private:
  double duration_, gain_;
  Reference reference_;
};

}  // namespace rtlplan::ds
