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
///   the same interface. Off the curve the tangential part is scaled so that the
///   closest phase advances at exactly ω (below), so a start off the curve keeps its
///   time.
///
/// Full pose: a motion may also carry an orientation along its reference, q*(s_j)
/// (unit quaternions, w first, each in the hemisphere of the previous) with its
/// angular velocity ω*(s_j) in the base frame, and then its field is a twist
/// (v, ω) = f̂(x, q) (`Twist`). Position-only motions have no orientation and ω = 0:
/// whoever runs them holds the tool's orientation (docs/full-pose.md).
///
/// Positions in m, velocities in m/s, angles in rad, angular velocities in rad/s
/// (base frame), times in s.
/// Allocates: at construction and fitting.  `Velocity` is real-time safe: no
/// allocation, no exception.

#include <Eigen/Core>
#include <cstddef>
#include <span>
#include <vector>

#include "rtlplan/core/math.h"

namespace rtlplan::ds {

/// The reference x*(s) of a motion, sampled: what target selection searches.
struct Reference {
  std::vector<Vec3> position;          ///< x*(s_j), m
  std::vector<Vec3> velocity;          ///< ẋ*(s_j), m/s
  bool periodic = false;               ///< wrap around at the end (else hold the last sample)
  double period = 0.0;                 ///< s, for periodic references
  int look_ahead = 0;                  ///< samples ahead of the closest one (docs/learning.md §4)
  std::vector<Quat> orientation;       ///< q*(s_j), unit; empty for a position-only motion
  std::vector<Vec3> angular_velocity;  ///< ω*(s_j), rad/s, base frame (with orientation)
};

class NominalMotion {
 public:
  virtual ~NominalMotion() = default;
  /// f̂(x), m/s. Real-time safe.
  virtual Vec3 Velocity(const Vec3& x) const noexcept = 0;
  virtual const Reference& reference() const noexcept = 0;
  /// The full-pose field at pose (x, q): v in m/s and ω in rad/s (base frame).
  /// Position-only motions give v = Velocity(x) and ω = 0. Real-time safe.
  virtual void Twist(const Vec3& x, const Quat& q, Vec3& v, Vec3& w) const noexcept {
    static_cast<void>(q);
    v = Velocity(x);
    w.setZero();
  }
  /// Whether the motion prescribes an orientation (its reference has one).
  bool full_pose() const noexcept { return !reference().orientation.empty(); }
};

/// The orientation part of a full-pose curve, a function of the curve's phase φ:
///     q_d(φ) = q̄ ⊗ Exp(r(φ)),   r(φ) = Σ_k a_k cos kφ + b_k sin kφ  (k = 0..H, b_0 = 0),
/// rotation vectors (rad) in the mean orientation q̄'s frame. It covers any loop that
/// stays within π of its mean, whichever sign the samples had (a quaternion series
/// would break where a loop's samples return as −q). Empty `a`: position only.
struct CurveOrientation {
  Quat mean = Quat::Identity();
  std::vector<Vec3> a, b;  ///< H + 1 each (b[0] unused)
  double gain = 5.0;       ///< k_R, 1/s: pull towards the curve's orientation
};

/// The rotation vectors' right Jacobian J_r(r): the body angular velocity of Exp(r(t))
/// is J_r(r) ṙ.
Mat3 RightJacobian(const Vec3& r) noexcept;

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

/// The design matrix of a Fourier series at `phases` (rad): one row per phase,
/// [1, cos φ, sin φ, cos 2φ, sin 2φ, …, cos Hφ, sin Hφ] (2H + 1 columns). Allocates.
Eigen::MatrixXd FourierBasis(std::span<const double> phases, int harmonics);

/// A closed curve with a phase, and its limit-cycle field
///     f̂(x) = α(x) ω x_d'(φ) + k (x_d(φ) − x),   α(x) = 1 − (x − x_d(φ))·x_d''(φ) / |x_d'(φ)|²,
/// φ = φ(x) the phase of the closest point. α makes the closest phase advance at
/// exactly ω wherever x is (1 on the curve; below 1 inside a bend, where the closest
/// point moves faster than x, above 1 outside it), clamped to [0.2, 5] (near a bend's
/// centre the closest point is ill-defined). So the period is T from any start, and a
/// start off the curve converges onto it at the rate k without falling behind or
/// running ahead in time.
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
  /// The same with a weight per point and a smoothing penalty: the coefficients minimise
  ///     Σ w_i |x_d(φ_i) − p_i)|² / Σ w_i + λ Σ_k k⁴ (|a_k|² + |b_k|²),
  /// λ = `smoothing` (the penalty on the curve's mean squared second derivative in φ, up
  /// to a factor 2).
  /// @throws std::invalid_argument as FitPhased, on a weight that is negative or not
  /// finite, weights summing to 0, or smoothing < 0.
  static FourierCurve FitWeighted(std::span<const double> phases, std::span<const Vec3> points,
                                  std::span<const double> weights, double smoothing, double period,
                                  const Options& options);
  /// A curve from its coefficients: a[0] the mean, a[k], b[k] for k = 1..H.
  FourierCurve(std::vector<Vec3> a, std::vector<Vec3> b, double period, const Options& options,
               CurveOrientation orientation = {});
  /// The orientation part fitted to unit quaternions at the given phases (each sample
  /// taken in the hemisphere of the previous), with the same harmonics as `options`.
  /// @throws std::invalid_argument on mismatched sizes, fewer than 2H+1 samples, or a
  /// sample more than 0.9π from the samples' mean orientation.
  static CurveOrientation FitOrientation(std::span<const double> phases,
                                         std::span<const Quat> orientations, int harmonics,
                                         double gain);

  Vec3 Velocity(const Vec3& x) const noexcept override;
  const Reference& reference() const noexcept override { return reference_; }
  /// v as `Velocity`; with an orientation part, ω = ω_d(φ) + k_R·OrientationError(q_d(φ), q)
  /// at the closest phase φ of x (the orientation follows the position's phase).
  void Twist(const Vec3& x, const Quat& q, Vec3& v, Vec3& w) const noexcept override;
  /// q_d(φ) and its angular velocity per radian of phase (base frame); identity and 0
  /// without an orientation part.
  void Orientation(double phase, Quat& q, Vec3& w_per_phase) const noexcept;
  const CurveOrientation& orientation() const noexcept { return orientation_; }

  Vec3 Position(double phase) const noexcept;    ///< x_d(φ)
  Vec3 Derivative(double phase) const noexcept;  ///< dx_d/dφ
  /// Phase of the closest point of the curve (grid search, then safeguarded Newton steps
  /// within a grid step of the nearest grid point).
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
  // f̂(x) at x's closest phase φ.
  Vec3 Field(const Vec3& x, double phi) const noexcept;
  static constexpr double kMinPhaseScale = 0.2, kMaxPhaseScale = 5.0;  // α's clamp

  std::vector<Vec3> a_, b_;  // index 0..H (b_[0] unused)
  double period_, omega_;
  Options options_;
  CurveOrientation orientation_;
  std::vector<Vec3> grid_;  // x_d at search_samples phases
  Reference reference_;
};

/// An open stroke run once (a wipe across, a stroke along a back): the stroke's path
/// x*(s_j), samples uniform in time over its duration T (Δt apart), and the field
///     f̂(x) = v_j + k (x*(s) − x),  s the closest point of the path's polyline to x,
/// on its segment j, taken `look_ahead` samples further, never past the end, and
/// v_j = (x*_{j+1} − x*_j)/Δt that segment's velocity (0 at the end). Each segment takes
/// Δt on the path whatever its length, so the stroke keeps the demonstration's time at
/// every sample (velocities interpolated between the samples take longer where the pace
/// changes fast: a stroke starting from rest ran a sample late); a segment of zero
/// length (a repeated sample: the arm paused) is never the closest, and gives its Δt to
/// the segments either side, half each, which run slower by as much: a field of
/// position alone cannot stop and go on, but it keeps the pause's time. It comes to rest at its
/// end: the last segment's velocity falls to 0 along it, and there the pull k (x*_end − x) is all
/// that is left. The reference is not periodic; its
/// `velocity` holds the path's velocities at the samples (central differences, 0 at
/// the end), for readers and target selection.
class StrokeMotion final : public NominalMotion {
 public:
  /// The most points a stroke has: `Velocity` is a pass over them (2,000: a few µs).
  static constexpr std::size_t kMaxPoints = 2000;
  /// @throws std::invalid_argument with fewer than 3 or more than kMaxPoints points, a point that
  /// is not finite, duration <= 0, gain <= 0 or look_ahead < 0.
  StrokeMotion(std::vector<Vec3> points, double duration, double gain, int look_ahead = 0);
  /// A full-pose stroke: one unit quaternion per point (taken hemisphere-continuous),
  /// followed with the pull `orientation_gain` (k_R, 1/s); the reference's ω*(s_j) by
  /// central differences of the log map, at rest at the end; the field turns each
  /// segment at ω_j = Log(q*_{j+1} q*_j⁻¹)/Δt.
  /// @throws std::invalid_argument as above, or on a count that differs from the
  /// points', a zero or non-finite quaternion, orientation_gain <= 0.
  StrokeMotion(std::vector<Vec3> points, std::vector<Quat> orientations, double duration,
               double gain, double orientation_gain, int look_ahead = 0);

  /// Real-time safe: a pass over the path's segments.
  Vec3 Velocity(const Vec3& x) const noexcept override;
  const Reference& reference() const noexcept override { return reference_; }
  /// With orientations: ω = ω_j + k_R·OrientationError(q*(s), q), q*(s) the slerp along
  /// the same segment as the position's target. Real-time safe.
  void Twist(const Vec3& x, const Quat& q, Vec3& v, Vec3& w) const noexcept override;
  double orientation_gain() const noexcept { return orientation_gain_; }

  double duration() const noexcept { return duration_; }
  double gain() const noexcept { return gain_; }
  const Vec3& end() const noexcept { return reference_.position.back(); }

 private:
  // The target on the path for x: segment sample j, next sample k, fraction u.
  void Target(const Vec3& x, std::size_t& j, std::size_t& k, double& u) const noexcept;
  // v_j (or ω_j) at fraction u of segment j: the last slows to rest at the end.
  Vec3 SegmentVelocity(const std::vector<Vec3>& per_segment, std::size_t j,
                       double u) const noexcept;

  double duration_, gain_, orientation_gain_ = 0.0;
  Reference reference_;
  std::vector<Vec3> mean_velocity_, mean_angular_velocity_;  // v_j, ω_j per segment (0 at the end)
  std::vector<double>
      segment_time_;  // each segment's time, s (Δt; a repeat's goes to its neighbours)
};

/// Makes a sequence of quaternions hemisphere-continuous (each in the hemisphere of
/// the previous) and unit.
void AlignHemispheres(std::vector<Quat>& q);

}  // namespace rtlplan::ds
