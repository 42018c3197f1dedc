#include "rtlplan/ds/nominal_motion.h"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "rtlplan/core/error.h"

namespace rtlplan::ds {

LinearAttractor::LinearAttractor(const Vec3& goal, double gain, double max_speed)
    : goal_(goal), gain_(gain), max_speed_(max_speed) {
  RTLPLAN_THROW_UNLESS(gain > 0.0, gain);
  RTLPLAN_THROW_UNLESS(max_speed > 0.0, max_speed);
  reference_.position = {goal};
  reference_.velocity = {Vec3::Zero()};
}

Vec3 LinearAttractor::Velocity(const Vec3& x) const noexcept {
  return ClampNorm(-gain_ * (x - goal_), max_speed_);
}

namespace {

// The coefficients' rows [a_0; a_1; b_1; …] as the series' a[0..H], b[0..H] (b[0] = 0).
void Unpack(const Eigen::MatrixXd& coef, int h, std::vector<Vec3>& a, std::vector<Vec3>& b) {
  a.assign(static_cast<std::size_t>(h + 1), Vec3::Zero());
  b.assign(static_cast<std::size_t>(h + 1), Vec3::Zero());
  a[0] = coef.row(0).transpose();
  for (int k = 1; k <= h; ++k) {
    a[static_cast<std::size_t>(k)] = coef.row(2 * k - 1).transpose();
    b[static_cast<std::size_t>(k)] = coef.row(2 * k).transpose();
  }
}

Eigen::MatrixXd Targets(std::span<const Vec3> values) {
  Eigen::MatrixXd target(static_cast<Eigen::Index>(values.size()), 3);
  for (std::size_t i = 0; i < values.size(); ++i)
    target.row(static_cast<Eigen::Index>(i)) = values[i].transpose();
  return target;
}

// The least-squares Fourier series of `values` at `phases` on [1, cos φ, sin φ, …,
// cos Hφ, sin Hφ]: a[0..H], b[0..H] (b[0] = 0).
void FitSeries(std::span<const double> phases, std::span<const Vec3> values, int h,
               std::vector<Vec3>& a, std::vector<Vec3>& b) {
  Unpack(FourierBasis(phases, h).colPivHouseholderQr().solve(Targets(values)), h, a, b);
}

// A series and its first two phase derivatives at once: one sin/cos, then the
// angle-addition recurrence for the harmonics. Real-time safe.
void EvaluateSeries(const std::vector<Vec3>& a, const std::vector<Vec3>& b, double phase, Vec3& p,
                    Vec3& d1, Vec3& d2) noexcept {
  const double c1 = std::cos(phase), s1 = std::sin(phase);
  double c = 1.0, s = 0.0;
  p = a[0];
  d1.setZero();
  d2.setZero();
  for (std::size_t k = 1; k < a.size(); ++k) {
    const double ck = c * c1 - s * s1;  // cos kφ, sin kφ from (k−1)φ
    s = s * c1 + c * s1;
    c = ck;
    const double kk = static_cast<double>(k);
    const Vec3 even = a[k] * c + b[k] * s;
    p += even;
    d1 += kk * (b[k] * c - a[k] * s);
    d2 -= (kk * kk) * even;
  }
}

}  // namespace

Eigen::MatrixXd FourierBasis(std::span<const double> phases, int harmonics) {
  Eigen::MatrixXd basis(static_cast<Eigen::Index>(phases.size()), 2 * harmonics + 1);
  for (std::size_t i = 0; i < phases.size(); ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    basis(r, 0) = 1.0;
    for (int k = 1; k <= harmonics; ++k) {
      basis(r, 2 * k - 1) = std::cos(k * phases[i]);
      basis(r, 2 * k) = std::sin(k * phases[i]);
    }
  }
  return basis;
}

void AlignHemispheres(std::vector<Quat>& q) {
  for (std::size_t i = 0; i < q.size(); ++i) {
    q[i].normalize();
    if (i > 0) q[i] = SameHemisphere(q[i], q[i - 1]);
  }
}

Mat3 RightJacobian(const Vec3& r) noexcept {
  const double t = r.norm();
  Mat3 k;
  k << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
  // J_r = I − (1 − cos θ)/θ² [r]× + (θ − sin θ)/θ³ [r]×², by their series near 0.
  const double c1 = t < 1e-4 ? 0.5 - t * t / 24.0 : (1.0 - std::cos(t)) / (t * t);
  const double c2 = t < 1e-4 ? 1.0 / 6.0 - t * t / 120.0 : (t - std::sin(t)) / (t * t * t);
  return Mat3::Identity() - c1 * k + c2 * k * k;
}

FourierCurve::FourierCurve(std::vector<Vec3> a, std::vector<Vec3> b, double period,
                           const Options& options, CurveOrientation orientation)
    : a_(std::move(a)),
      b_(std::move(b)),
      period_(period),
      options_(options),
      orientation_(std::move(orientation)) {
  RTLPLAN_THROW_UNLESS(period > 0.0, period);
  RTLPLAN_THROW_UNLESS(!a_.empty() && a_.size() == b_.size(), a_.size(), b_.size());
  RTLPLAN_THROW_UNLESS(orientation_.a.size() == orientation_.b.size() &&
                           (orientation_.a.empty() || orientation_.a.size() == a_.size()),
                       orientation_.a.size(), orientation_.b.size(), a_.size());
  RTLPLAN_THROW_UNLESS(orientation_.a.empty() || orientation_.gain > 0.0, orientation_.gain);
  RTLPLAN_THROW_UNLESS(orientation_.mean.coeffs().allFinite() && orientation_.mean.norm() > 0.0,
                       orientation_.mean.norm());
  orientation_.mean.normalize();
  RTLPLAN_THROW_UNLESS(options.search_samples >= 8, options.search_samples);
  RTLPLAN_THROW_UNLESS(options.reference_samples >= 2, options.reference_samples);
  omega_ = 2.0 * std::numbers::pi / period;
  grid_.resize(options.search_samples);
  for (int i = 0; i < options.search_samples; ++i) {
    grid_[i] = Position(2.0 * std::numbers::pi * i / options.search_samples);
  }
  reference_.periodic = true;
  reference_.period = period;
  reference_.look_ahead = options.look_ahead;
  for (int i = 0; i < options.reference_samples; ++i) {
    const double phi = 2.0 * std::numbers::pi * i / options.reference_samples;
    reference_.position.push_back(Position(phi));
    reference_.velocity.push_back(omega_ * Derivative(phi));
    if (!orientation_.a.empty()) {
      Quat q;
      Vec3 w;
      Orientation(phi, q, w);
      if (!reference_.orientation.empty()) q = SameHemisphere(q, reference_.orientation.back());
      reference_.orientation.push_back(q);
      reference_.angular_velocity.push_back(omega_ * w);
    }
  }
}

CurveOrientation FourierCurve::FitOrientation(std::span<const double> phases,
                                              std::span<const Quat> orientations, int harmonics,
                                              double gain) {
  const int h = harmonics;
  const int n = static_cast<int>(orientations.size());
  RTLPLAN_THROW_UNLESS(h >= 1, h);
  RTLPLAN_THROW_UNLESS(phases.size() == orientations.size(), phases.size(), orientations.size());
  RTLPLAN_THROW_UNLESS(n >= 2 * h + 1, n, h);
  RTLPLAN_THROW_UNLESS(gain > 0.0 && std::isfinite(gain), gain);
  std::vector<Quat> q(orientations.begin(), orientations.end());
  for (const Quat& o : q) RTLPLAN_THROW_UNLESS(o.coeffs().allFinite() && o.norm() > 1e-6, o.norm());
  AlignHemispheres(q);
  // The mean: the normalised sum, each sample in the hemisphere of the first (the
  // chordal mean, the rotation closest to all samples in the quaternions' metric).
  Eigen::Vector4d sum = Eigen::Vector4d::Zero();
  for (const Quat& o : q) sum += SameHemisphere(o, q.front()).coeffs();
  RTLPLAN_THROW_UNLESS(sum.norm() > 1e-6, sum.norm());
  CurveOrientation out;
  out.mean = Quat(sum.normalized());
  out.gain = gain;
  std::vector<Vec3> r(q.size());
  for (std::size_t i = 0; i < q.size(); ++i) {
    r[i] = LogMap(out.mean.conjugate() * q[i]);
    RTLPLAN_THROW_UNLESS(r[i].norm() <= 0.9 * std::numbers::pi, r[i].norm());
  }
  FitSeries(phases, r, h, out.a, out.b);
  return out;
}

void FourierCurve::Orientation(double phase, Quat& q, Vec3& w_per_phase) const noexcept {
  if (orientation_.a.empty()) {
    q = Quat::Identity();
    w_per_phase.setZero();
    return;
  }
  Vec3 r, dr, d2r;
  EvaluateSeries(orientation_.a, orientation_.b, phase, r, dr, d2r);
  q = orientation_.mean * ExpMap(r);
  // Body angular velocity J_r(r)·dr, turned into the base frame.
  w_per_phase = q * (RightJacobian(r) * dr);
}

void FourierCurve::Twist(const Vec3& x, const Quat& q, Vec3& v, Vec3& w) const noexcept {
  const double phi = ClosestPhase(x);
  v = Field(x, phi);
  if (orientation_.a.empty()) {
    w.setZero();
    return;
  }
  Quat qd;
  Vec3 wd;
  Orientation(phi, qd, wd);
  w = omega_ * wd + orientation_.gain * OrientationError(qd, q);
}

FourierCurve FourierCurve::Fit(std::span<const Vec3> points, double period,
                               const Options& options) {
  std::vector<double> phases(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    phases[i] =
        2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(points.size());
  return FitPhased(phases, points, period, options);
}

FourierCurve FourierCurve::FitPhased(std::span<const double> phases, std::span<const Vec3> points,
                                     double period, const Options& options) {
  const int h = options.harmonics;
  const int n = static_cast<int>(points.size());
  RTLPLAN_THROW_UNLESS(h >= 1, h);
  RTLPLAN_THROW_UNLESS(phases.size() == points.size(), phases.size(), points.size());
  RTLPLAN_THROW_UNLESS(n >= 2 * h + 1, n, h);
  std::vector<Vec3> a, b;
  FitSeries(phases, points, h, a, b);
  return FourierCurve(std::move(a), std::move(b), period, options);
}

FourierCurve FourierCurve::FitWeighted(std::span<const double> phases, std::span<const Vec3> points,
                                       std::span<const double> weights, double smoothing,
                                       double period, const Options& options) {
  const int h = options.harmonics;
  const int n = static_cast<int>(points.size());
  RTLPLAN_THROW_UNLESS(h >= 1, h);
  RTLPLAN_THROW_UNLESS(phases.size() == points.size() && weights.size() == points.size(),
                       phases.size(), points.size(), weights.size());
  RTLPLAN_THROW_UNLESS(n >= 2 * h + 1, n, h);
  RTLPLAN_THROW_UNLESS(smoothing >= 0.0 && std::isfinite(smoothing), smoothing);
  double total = 0;
  for (const double w : weights) {
    RTLPLAN_THROW_UNLESS(w >= 0.0 && std::isfinite(w), w);
    total += w;
  }
  RTLPLAN_THROW_UNLESS(total > 0.0, total);
  // The normal equations (BᵀWB / Σw + λD) c = BᵀWy / Σw, D = diag(k⁴).
  const Eigen::MatrixXd basis = FourierBasis(phases, h);
  const Eigen::Map<const Eigen::VectorXd> w(weights.data(), n);
  const Eigen::MatrixXd weighted = w.asDiagonal() * basis;
  Eigen::MatrixXd normal = basis.transpose() * weighted / total;
  for (int k = 1; k <= h; ++k) {
    const double q = smoothing * std::pow(static_cast<double>(k), 4);
    normal(2 * k - 1, 2 * k - 1) += q;
    normal(2 * k, 2 * k) += q;
  }
  const Eigen::MatrixXd coef = normal.ldlt().solve(weighted.transpose() * Targets(points) / total);
  RTLPLAN_THROW_UNLESS(coef.allFinite(), h, smoothing);
  std::vector<Vec3> a, b;
  Unpack(coef, h, a, b);
  return FourierCurve(std::move(a), std::move(b), period, options);
}

void FourierCurve::Evaluate(double phase, Vec3& p, Vec3& d1, Vec3& d2) const noexcept {
  EvaluateSeries(a_, b_, phase, p, d1, d2);
}

Vec3 FourierCurve::Position(double phase) const noexcept {
  Vec3 p, d1, d2;
  Evaluate(phase, p, d1, d2);
  return p;
}

Vec3 FourierCurve::Derivative(double phase) const noexcept {
  Vec3 p, d1, d2;
  Evaluate(phase, p, d1, d2);
  return d1;
}

double FourierCurve::ClosestPhase(const Vec3& x) const noexcept {
  // Coarse: the nearest grid point.
  std::size_t best = 0;
  double best_d = (grid_[0] - x).squaredNorm();
  for (std::size_t i = 1; i < grid_.size(); ++i) {
    const double d = (grid_[i] - x).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best = i;
    }
  }
  // Fine: the minimum of |x_d(φ) − x|² within a grid step either side, where its slope
  // g(φ) = (x_d(φ) − x)·x_d'(φ) changes sign: Newton steps, and halving the bracket where
  // Newton would leave it or the curvature term makes g' ≤ 0 (a slow stretch, where
  // |x_d'|² is small, would otherwise stop the search at the grid point).
  const double step = 2.0 * std::numbers::pi / static_cast<double>(grid_.size());
  const double centre = step * static_cast<double>(best);
  auto slope = [&](double phi, double* dg) {
    Vec3 p, d1, d2;
    Evaluate(phi, p, d1, d2);
    if (dg) *dg = d1.squaredNorm() + (p - x).dot(d2);
    return (p - x).dot(d1);
  };
  double lo = centre - step, hi = centre + step;
  const double g_lo = slope(lo, nullptr), g_hi = slope(hi, nullptr);
  if (!(g_lo < 0.0 && g_hi > 0.0)) {
    // No sign change across the bracket: Newton from the grid point, as far as it goes.
    double phi = centre;
    for (int it = 0; it < 3; ++it) {
      double dg = 0;
      const double g = slope(phi, &dg);
      if (!(dg > 0.0)) break;
      phi -= std::clamp(g / dg, -step, step);
    }
    return phi;
  }
  double phi = centre;
  for (int it = 0; it < 8; ++it) {
    double dg = 0;
    const double g = slope(phi, &dg);
    if (g < 0.0) {
      lo = phi;
    } else {
      hi = phi;
    }
    const double newton = dg > 0.0 ? phi - g / dg : lo - 1.0;
    const double next = newton >= lo && newton <= hi ? newton : 0.5 * (lo + hi);
    if (std::abs(next - phi) < 1e-12) break;
    phi = next;
  }
  return phi;
}

Vec3 FourierCurve::Field(const Vec3& x, double phi) const noexcept {
  Vec3 p, d1, d2;
  Evaluate(phi, p, d1, d2);
  // The tangential speed that keeps the closest phase advancing at ω (d/dt of
  // (x_d(φ) − x)·x_d'(φ) = 0 with φ̇ = ω), clamped where the closest point is ill-defined.
  const double speed2 = d1.squaredNorm();
  const double alpha =
      speed2 > 0.0 ? std::clamp(1.0 - (x - p).dot(d2) / speed2, kMinPhaseScale, kMaxPhaseScale)
                   : 1.0;
  return alpha * omega_ * d1 + options_.gain * (p - x);
}

Vec3 FourierCurve::Velocity(const Vec3& x) const noexcept { return Field(x, ClosestPhase(x)); }

StrokeMotion::StrokeMotion(std::vector<Vec3> points, double duration, double gain, int look_ahead)
    : duration_(duration), gain_(gain) {
  RTLPLAN_THROW_UNLESS(points.size() >= 3 && points.size() <= kMaxPoints, points.size());
  RTLPLAN_THROW_UNLESS(duration > 0.0 && std::isfinite(duration), duration);
  RTLPLAN_THROW_UNLESS(gain > 0.0 && std::isfinite(gain), gain);
  RTLPLAN_THROW_UNLESS(look_ahead >= 0, look_ahead);
  for (const Vec3& p : points) RTLPLAN_THROW_UNLESS(p.allFinite(), p.x(), p.y(), p.z());
  const std::size_t n = points.size();
  const double dt = duration / static_cast<double>(n - 1);
  reference_.velocity.resize(n);
  reference_.velocity[0] = (points[1] - points[0]) / dt;
  for (std::size_t i = 1; i + 1 < n; ++i)
    reference_.velocity[i] = (points[i + 1] - points[i - 1]) / (2 * dt);
  reference_.velocity[n - 1] = Vec3::Zero();  // at rest at the end
  // Each segment's velocity as the field runs it: its length over its time, Δt, along it;
  // a segment of zero length (a repeated sample) gives its Δt to its neighbours, half
  // each, so that the pause's time is kept.
  segment_time_.assign(n, dt);
  segment_time_[n - 1] = 0.0;
  for (std::size_t j = 0; j + 1 < n; ++j) {
    if ((points[j + 1] - points[j]).squaredNorm() > 0.0) continue;
    segment_time_[j] -= dt;
    std::size_t before = j, after = j + 1;
    while (before > 0 && (points[before] - points[before - 1]).squaredNorm() == 0.0) --before;
    while (after + 1 < n && (points[after + 1] - points[after]).squaredNorm() == 0.0) ++after;
    const bool has_before = before > 0, has_after = after + 1 < n;
    if (has_before) segment_time_[before - 1] += has_after ? 0.5 * dt : dt;
    if (has_after) segment_time_[after] += has_before ? 0.5 * dt : dt;
  }
  mean_velocity_.assign(n, Vec3::Zero());
  for (std::size_t j = 0; j + 1 < n; ++j) {
    if (segment_time_[j] > 0.0) mean_velocity_[j] = (points[j + 1] - points[j]) / segment_time_[j];
  }
  reference_.position = std::move(points);
  reference_.periodic = false;
  reference_.period = 0.0;
  reference_.look_ahead = look_ahead;
}

StrokeMotion::StrokeMotion(std::vector<Vec3> points, std::vector<Quat> orientations,
                           double duration, double gain, double orientation_gain, int look_ahead)
    : StrokeMotion(std::move(points), duration, gain, look_ahead) {
  const std::size_t n = reference_.position.size();
  RTLPLAN_THROW_UNLESS(orientations.size() == n, orientations.size(), n);
  RTLPLAN_THROW_UNLESS(orientation_gain > 0.0 && std::isfinite(orientation_gain), orientation_gain);
  for (const Quat& o : orientations)
    RTLPLAN_THROW_UNLESS(o.coeffs().allFinite() && o.norm() > 1e-6, o.norm());
  AlignHemispheres(orientations);
  orientation_gain_ = orientation_gain;
  const double dt = duration / static_cast<double>(n - 1);
  reference_.angular_velocity.resize(n);
  mean_angular_velocity_.assign(n, Vec3::Zero());
  reference_.angular_velocity[0] =
      OrientationError(orientations[1], orientations[0]) / dt;  // Log(q1 q0⁻¹) / dt
  for (std::size_t i = 1; i + 1 < n; ++i) {
    reference_.angular_velocity[i] =
        OrientationError(orientations[i + 1], orientations[i - 1]) / (2 * dt);
  }
  reference_.angular_velocity[n - 1] = Vec3::Zero();
  for (std::size_t i = 0; i + 1 < n; ++i) {
    if (segment_time_[i] > 0.0)
      mean_angular_velocity_[i] =
          OrientationError(orientations[i + 1], orientations[i]) / segment_time_[i];
  }
  reference_.orientation = std::move(orientations);
}

void StrokeMotion::Target(const Vec3& x, std::size_t& j, std::size_t& k, double& u) const noexcept {
  const std::vector<Vec3>& p = reference_.position;
  // The closest point of the polyline: segment j, fraction u along it.
  std::size_t best = 0;
  double best_u = 0.0, best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    const Vec3 seg = p[i + 1] - p[i];
    const double len2 = seg.squaredNorm();
    if (!(len2 > 0.0)) continue;  // a repeated sample: its neighbours' segments hold it
    const double f = std::clamp((x - p[i]).dot(seg) / len2, 0.0, 1.0);
    const double d = (p[i] + f * seg - x).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best = i;
      best_u = f;
    }
  }
  const std::size_t last = p.size() - 1;
  j = std::min(best + static_cast<std::size_t>(reference_.look_ahead), last);
  k = std::min(j + 1, last);
  u = best_u;
}

Vec3 StrokeMotion::SegmentVelocity(const std::vector<Vec3>& per_segment, std::size_t j,
                                   double u) const noexcept {
  // The last segment slows to rest at the end (the rollout nears it as e^(−t/Δt)).
  return j + 2 == reference_.position.size() ? Vec3((1.0 - u) * per_segment[j]) : per_segment[j];
}

Vec3 StrokeMotion::Velocity(const Vec3& x) const noexcept {
  const std::vector<Vec3>& p = reference_.position;
  std::size_t j = 0, k = 0;
  double u = 0.0;
  Target(x, j, k, u);
  const Vec3 at = p[j] + u * (p[k] - p[j]);
  return SegmentVelocity(mean_velocity_, j, u) + gain_ * (at - x);
}

void StrokeMotion::Twist(const Vec3& x, const Quat& q, Vec3& v, Vec3& w) const noexcept {
  const Reference& r = reference_;
  std::size_t j = 0, k = 0;
  double u = 0.0;
  Target(x, j, k, u);
  v = SegmentVelocity(mean_velocity_, j, u) +
      gain_ * (r.position[j] + u * (r.position[k] - r.position[j]) - x);
  if (r.orientation.empty()) {
    w.setZero();
    return;
  }
  const Quat at = r.orientation[j].slerp(u, r.orientation[k]);
  w = SegmentVelocity(mean_angular_velocity_, j, u) + orientation_gain_ * OrientationError(at, q);
}

}  // namespace rtlplan::ds
