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

// The least-squares Fourier series of `values` at `phases` on [1, cos φ, sin φ, …,
// cos Hφ, sin Hφ]: a[0..H], b[0..H] (b[0] = 0).
void FitSeries(std::span<const double> phases, std::span<const Vec3> values, int h,
               std::vector<Vec3>& a, std::vector<Vec3>& b) {
  const int n = static_cast<int>(values.size());
  Eigen::MatrixXd basis(n, 2 * h + 1);
  Eigen::MatrixXd target(n, 3);
  for (int i = 0; i < n; ++i) {
    const double phi = phases[static_cast<std::size_t>(i)];
    basis(i, 0) = 1.0;
    for (int k = 1; k <= h; ++k) {
      basis(i, 2 * k - 1) = std::cos(k * phi);
      basis(i, 2 * k) = std::sin(k * phi);
    }
    target.row(i) = values[static_cast<std::size_t>(i)].transpose();
  }
  const Eigen::MatrixXd coef = basis.colPivHouseholderQr().solve(target);
  a.assign(static_cast<std::size_t>(h + 1), Vec3::Zero());
  b.assign(static_cast<std::size_t>(h + 1), Vec3::Zero());
  a[0] = coef.row(0).transpose();
  for (int k = 1; k <= h; ++k) {
    a[static_cast<std::size_t>(k)] = coef.row(2 * k - 1).transpose();
    b[static_cast<std::size_t>(k)] = coef.row(2 * k).transpose();
  }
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
  Vec3 p, d1, d2;
  Evaluate(phi, p, d1, d2);
  v = omega_ * d1 + options_.gain * (p - x);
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
  // Coarse: the nearest grid point; fine: Newton on g(φ) = (x_d(φ) − x)·x_d'(φ).
  std::size_t best = 0;
  double best_d = (grid_[0] - x).squaredNorm();
  for (std::size_t i = 1; i < grid_.size(); ++i) {
    const double d = (grid_[i] - x).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best = i;
    }
  }
  const double step = 2.0 * std::numbers::pi / static_cast<double>(grid_.size());
  double phi = step * static_cast<double>(best);
  for (int it = 0; it < 3; ++it) {
    Vec3 p, d1, d2;
    Evaluate(phi, p, d1, d2);
    const double g = (p - x).dot(d1);
    const double dg = d1.squaredNorm() + (p - x).dot(d2);
    if (!(dg > 0.0)) break;
    const double delta = std::clamp(g / dg, -step, step);
    phi -= delta;
  }
  return phi;
}

Vec3 FourierCurve::Velocity(const Vec3& x) const noexcept {
  const double phi = ClosestPhase(x);
  Vec3 p, d1, d2;
  Evaluate(phi, p, d1, d2);
  return omega_ * d1 + options_.gain * (p - x);
}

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
  reference_.angular_velocity[0] =
      OrientationError(orientations[1], orientations[0]) / dt;  // Log(q1 q0⁻¹) / dt
  for (std::size_t i = 1; i + 1 < n; ++i) {
    reference_.angular_velocity[i] =
        OrientationError(orientations[i + 1], orientations[i - 1]) / (2 * dt);
  }
  reference_.angular_velocity[n - 1] = Vec3::Zero();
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
    const double f = len2 > 0.0 ? std::clamp((x - p[i]).dot(seg) / len2, 0.0, 1.0) : 0.0;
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

Vec3 StrokeMotion::Velocity(const Vec3& x) const noexcept {
  const std::vector<Vec3>& p = reference_.position;
  const std::vector<Vec3>& v = reference_.velocity;
  std::size_t j = 0, k = 0;
  double u = 0.0;
  Target(x, j, k, u);
  const Vec3 at = p[j] + u * (p[k] - p[j]);
  const Vec3 vel = v[j] + u * (v[k] - v[j]);
  return vel + gain_ * (at - x);
}

void StrokeMotion::Twist(const Vec3& x, const Quat& q, Vec3& v, Vec3& w) const noexcept {
  const Reference& r = reference_;
  std::size_t j = 0, k = 0;
  double u = 0.0;
  Target(x, j, k, u);
  v = r.velocity[j] + u * (r.velocity[k] - r.velocity[j]) +
      gain_ * (r.position[j] + u * (r.position[k] - r.position[j]) - x);
  if (r.orientation.empty()) {
    w.setZero();
    return;
  }
  const Quat at = r.orientation[j].slerp(u, r.orientation[k]);
  w = r.angular_velocity[j] + u * (r.angular_velocity[k] - r.angular_velocity[j]) +
      orientation_gain_ * OrientationError(at, q);
}

}  // namespace rtlplan::ds
