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

FourierCurve::FourierCurve(std::vector<Vec3> a, std::vector<Vec3> b, double period,
                           const Options& options)
    : a_(std::move(a)), b_(std::move(b)), period_(period), options_(options) {
  RTLPLAN_THROW_UNLESS(period > 0.0, period);
  RTLPLAN_THROW_UNLESS(!a_.empty() && a_.size() == b_.size(), a_.size(), b_.size());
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
  }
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
  // Least squares on [1, cos φ, sin φ, ..., cos Hφ, sin Hφ].
  Eigen::MatrixXd basis(n, 2 * h + 1);
  Eigen::MatrixXd target(n, 3);
  for (int i = 0; i < n; ++i) {
    const double phi = phases[static_cast<std::size_t>(i)];
    basis(i, 0) = 1.0;
    for (int k = 1; k <= h; ++k) {
      basis(i, 2 * k - 1) = std::cos(k * phi);
      basis(i, 2 * k) = std::sin(k * phi);
    }
    target.row(i) = points[static_cast<std::size_t>(i)].transpose();
  }
  const Eigen::MatrixXd coef = basis.colPivHouseholderQr().solve(target);
  std::vector<Vec3> a(h + 1), b(h + 1, Vec3::Zero());
  a[0] = coef.row(0).transpose();
  for (int k = 1; k <= h; ++k) {
    a[k] = coef.row(2 * k - 1).transpose();
    b[k] = coef.row(2 * k).transpose();
  }
  return FourierCurve(std::move(a), std::move(b), period, options);
}

void FourierCurve::Evaluate(double phase, Vec3& p, Vec3& d1, Vec3& d2) const noexcept {
  const double c1 = std::cos(phase), s1 = std::sin(phase);
  double c = 1.0, s = 0.0;
  p = a_[0];
  d1.setZero();
  d2.setZero();
  for (std::size_t k = 1; k < a_.size(); ++k) {
    const double ck = c * c1 - s * s1;  // cos kφ, sin kφ from (k−1)φ
    s = s * c1 + c * s1;
    c = ck;
    const double kk = static_cast<double>(k);
    const Vec3 even = a_[k] * c + b_[k] * s;
    p += even;
    d1 += kk * (b_[k] * c - a_[k] * s);
    d2 -= (kk * kk) * even;
  }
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

Vec3 StrokeMotion::Velocity(const Vec3& x) const noexcept {
  const std::vector<Vec3>& p = reference_.position;
  const std::vector<Vec3>& v = reference_.velocity;
  // The closest point of the polyline: segment j, fraction u along it.
  std::size_t best = 0;
  double best_u = 0.0, best_d = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j + 1 < p.size(); ++j) {
    const Vec3 seg = p[j + 1] - p[j];
    const double len2 = seg.squaredNorm();
    const double u = len2 > 0.0 ? std::clamp((x - p[j]).dot(seg) / len2, 0.0, 1.0) : 0.0;
    const double d = (p[j] + u * seg - x).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best = j;
      best_u = u;
    }
  }
  const std::size_t last = p.size() - 1;
  const std::size_t j = std::min(best + static_cast<std::size_t>(reference_.look_ahead), last);
  const std::size_t k = std::min(j + 1, last);
  const Vec3 at = p[j] + best_u * (p[k] - p[j]);
  const Vec3 vel = v[j] + best_u * (v[k] - v[j]);
  return vel + gain_ * (at - x);
}

}  // namespace rtlplan::ds
