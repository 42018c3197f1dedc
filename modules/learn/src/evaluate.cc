#include "rtlplan/learn/evaluate.h"

#include "rtlplan/plot/figure.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <random>
#include <sstream>

#include "cycle_period.h"
#include "rtlplan/core/error.h"
#include "rtlplan/ds/motion_model.h"

namespace rtlplan::learn {

namespace {

constexpr double kPi = std::numbers::pi;

double MeanDuration(const std::vector<ds::Demonstration>& demos) {
  double t = 0;
  for (const auto& d : demos) t += d.duration;
  return t / static_cast<double>(demos.size());
}

double SegmentDistance(const Vec3& x, const Vec3& a, const Vec3& b) noexcept {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((x - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (x - (a + t * ab)).norm();
}

}  // namespace

double PhaseShift(const ds::Demonstration& a, const ds::Demonstration& b, int grid) {
  RTLPLAN_THROW_UNLESS(a.position.size() >= 3 && b.position.size() >= 3 && grid >= 2,
                       a.position.size(), b.position.size(), grid);
  // A closed period sampled at phase j/grid (the last sample repeats the first).
  auto at = [grid](const ds::Demonstration& d, int j) -> const Vec3& {
    const std::size_t n = d.position.size() - 1;
    const auto i = static_cast<std::size_t>(
                       std::lround(static_cast<double>(j % grid) / grid * static_cast<double>(n))) %
                   n;
    return d.position[i];
  };
  int best_shift = 0;
  double best = 1e300;
  for (int s = 0; s < grid; ++s) {
    double cost = 0;
    for (int j = 0; j < grid && cost < best; ++j) cost += (at(b, j + s) - at(a, j)).squaredNorm();
    if (cost < best) {
      best = cost;
      best_shift = s;
    }
  }
  return static_cast<double>(best_shift) / grid;
}

FourierOrder ChooseFourierOrder(std::span<const double> phases, std::span<const Vec3> points,
                                std::span<const double> weights, int max_harmonics, int folds,
                                const std::vector<bool>& scored) {
  const auto n = static_cast<Eigen::Index>(points.size());
  RTLPLAN_THROW_UNLESS(phases.size() == points.size() && weights.size() == points.size() &&
                           (scored.empty() || scored.size() == points.size()),
                       phases.size(), points.size(), weights.size(), scored.size());
  RTLPLAN_THROW_UNLESS(n >= 12 && folds >= 2, n, folds);
  FourierOrder out;
  out.chosen = true;
  out.folds = folds;
  out.max_harmonics = std::max(2, std::min(max_harmonics, static_cast<int>(n / 4)));
  const int top = out.max_harmonics, p_top = 2 * top + 1;
  // The normal equations of every fit are sub-blocks of the largest basis's: the whole
  // Gram matrix less the held-out stretch's.
  const Eigen::MatrixXd basis = ds::FourierBasis(phases, top);
  Eigen::MatrixXd target(n, 3);
  for (Eigen::Index i = 0; i < n; ++i)
    target.row(i) = points[static_cast<std::size_t>(i)].transpose();
  const Eigen::Map<const Eigen::VectorXd> w(weights.data(), n);
  std::vector<std::vector<Eigen::Index>> rows(static_cast<std::size_t>(folds));
  for (Eigen::Index i = 0; i < n; ++i) {
    const double u = phases[static_cast<std::size_t>(i)] / (2 * kPi);
    const double frac = u - std::floor(u);
    rows[static_cast<std::size_t>(std::min(folds - 1, static_cast<int>(frac * folds)))].push_back(
        i);
  }
  std::vector<Eigen::MatrixXd> gram(static_cast<std::size_t>(folds)),
      rhs(static_cast<std::size_t>(folds));
  Eigen::MatrixXd gram_all = Eigen::MatrixXd::Zero(p_top, p_top);
  Eigen::MatrixXd rhs_all = Eigen::MatrixXd::Zero(p_top, 3);
  for (int f = 0; f < folds; ++f) {
    Eigen::MatrixXd& g = gram[static_cast<std::size_t>(f)];
    Eigen::MatrixXd& r = rhs[static_cast<std::size_t>(f)];
    g = Eigen::MatrixXd::Zero(p_top, p_top);
    r = Eigen::MatrixXd::Zero(p_top, 3);
    for (const Eigen::Index i : rows[static_cast<std::size_t>(f)]) {
      g.noalias() += w(i) * basis.row(i).transpose() * basis.row(i);
      r.noalias() += w(i) * basis.row(i).transpose() * target.row(i);
    }
    gram_all += g;
    rhs_all += r;
  }
  const double total = w.sum();
  RTLPLAN_THROW_UNLESS(total > 0.0, total);
  constexpr double kSmoothing[] = {0.0, 1e-9, 3e-9, 1e-8, 3e-8, 1e-7, 3e-7, 1e-6, 3e-6, 1e-5};
  double best = std::numeric_limits<double>::infinity();
  for (int h = 2; h <= top; h += h < 20 ? 2 : 3) {
    const int p = 2 * h + 1;
    double best_here = std::numeric_limits<double>::infinity();
    for (const double lambda : kSmoothing) {
      double sum = 0;
      Eigen::Index count = 0;
      for (int f = 0; f < folds; ++f) {
        const auto& held = rows[static_cast<std::size_t>(f)];
        if (held.empty()) continue;
        // The fit without the stretch (as FitWeighted: normalised by the weights kept).
        double kept = total;
        for (const Eigen::Index i : held) kept -= w(i);
        if (!(kept > 0.0)) continue;
        Eigen::MatrixXd a =
            (gram_all.topLeftCorner(p, p) - gram[static_cast<std::size_t>(f)].topLeftCorner(p, p)) /
            kept;
        for (int k = 1; k <= h; ++k) {
          const double q = lambda * std::pow(static_cast<double>(k), 4);
          a(2 * k - 1, 2 * k - 1) += q;
          a(2 * k, 2 * k) += q;
        }
        a.diagonal().array() += 1e-12;  // a hole the basis can oscillate in, still solvable
        const Eigen::MatrixXd c = a.ldlt().solve(
            (rhs_all.topRows(p) - rhs[static_cast<std::size_t>(f)].topRows(p)) / kept);
        for (const Eigen::Index i : held) {
          if (!scored.empty() && !scored[static_cast<std::size_t>(i)]) continue;
          sum += (basis.row(i).head(p) * c - target.row(i)).squaredNorm();
          ++count;
        }
      }
      const double rmse = count > 0 ? std::sqrt(sum / static_cast<double>(count)) : 1e300;
      out.ranked.push_back({h, lambda, rmse});
      if (!(rmse < best_here)) continue;
      best_here = rmse;
      if (rmse < best) {
        best = rmse;
        out.harmonics = h;
        out.smoothing = lambda;
        out.held_out = rmse;
      }
    }
    out.tried.emplace_back(h, best_here);
  }
  std::stable_sort(out.ranked.begin(), out.ranked.end(),
                   [](const auto& x, const auto& y) { return x.held_out < y.held_out; });
  return out;
}

namespace {

// A point the fit holds: its residual's part along `direction` (unit) weighs `pin`
// times a sample's.
struct Pin {
  std::size_t sample = 0;
  Vec3 direction = Vec3::UnitX();
};

// The penalised least-squares Fourier series of the points (as ds::FourierCurve's
// FitPhased, with the smoothing λ Σ k⁴ (|a_k|² + |b_k|²) on the mean squared residual),
// with pins: each adds (pin − 1)/n (r_i·u)² for its sample i and direction u, a rank-one
// term of the normal equations; all of them are one Woodbury update of the plain fit.
// The residuals r along the pins solve (I + G) r = r₀, G_de = s² (b_d·A⁻¹b_e)(u_d·u_e),
// s² = (pin − 1)/n and r₀ the plain fit's; then C = C₀ − Σ_d s² r_d (A⁻¹b_d) u_dᵀ.
void FitPinned(std::span<const double> phases, std::span<const Vec3> points, int h,
               double smoothing, const std::vector<Pin>& pins, double pin, std::vector<Vec3>& a,
               std::vector<Vec3>& b) {
  const Eigen::MatrixXd basis = ds::FourierBasis(phases, h);
  const auto n = static_cast<double>(points.size());
  Eigen::MatrixXd target(basis.rows(), 3);
  for (Eigen::Index i = 0; i < basis.rows(); ++i)
    target.row(i) = points[static_cast<std::size_t>(i)].transpose();
  Eigen::MatrixXd normal = basis.transpose() * basis / n;
  for (int k = 1; k <= h; ++k) {
    const double q = smoothing * std::pow(static_cast<double>(k), 4);
    normal(2 * k - 1, 2 * k - 1) += q;
    normal(2 * k, 2 * k) += q;
  }
  const Eigen::LDLT<Eigen::MatrixXd> solve(normal);
  Eigen::MatrixXd coef = solve.solve(basis.transpose() * target / n);  // (2H+1) × 3
  if (pin > 1.0 && !pins.empty()) {
    const auto k = static_cast<Eigen::Index>(pins.size());
    const double s = std::sqrt((pin - 1.0) / n);
    Eigen::MatrixXd influence(normal.rows(), k);  // A⁻¹ b_d
    Eigen::VectorXd residual(k);                  // s r₀
    for (Eigen::Index d = 0; d < k; ++d) {
      const Pin& p = pins[static_cast<std::size_t>(d)];
      const auto i = static_cast<Eigen::Index>(p.sample);
      influence.col(d) = solve.solve(basis.row(i).transpose());
      residual(d) = s * (basis.row(i) * coef - target.row(i)).dot(p.direction.transpose());
    }
    Eigen::MatrixXd gram = Eigen::MatrixXd::Identity(k, k);
    for (Eigen::Index d = 0; d < k; ++d) {
      const Pin& p = pins[static_cast<std::size_t>(d)];
      for (Eigen::Index e = 0; e < k; ++e)
        gram(d, e) += s * s * basis.row(static_cast<Eigen::Index>(p.sample)).dot(influence.col(e)) *
                      p.direction.dot(pins[static_cast<std::size_t>(e)].direction);
    }
    const Eigen::VectorXd weight = gram.ldlt().solve(residual);  // s r
    for (Eigen::Index d = 0; d < k; ++d)
      coef -= s * weight(d) * influence.col(d) *
              pins[static_cast<std::size_t>(d)].direction.transpose();
  }
  a.assign(static_cast<std::size_t>(h + 1), Vec3::Zero());
  b.assign(static_cast<std::size_t>(h + 1), Vec3::Zero());
  a[0] = coef.row(0).transpose();
  for (int m = 1; m <= h; ++m) {
    a[static_cast<std::size_t>(m)] = coef.row(2 * m - 1).transpose();
    b[static_cast<std::size_t>(m)] = coef.row(2 * m).transpose();
  }
}

}  // namespace

ds::FourierCurve LearnFourier(const std::vector<ds::Demonstration>& demos,
                              const FourierLearnOptions& options, FourierOrder* order) {
  RTLPLAN_THROW_UNLESS(!demos.empty(), demos.size());
  RTLPLAN_THROW_UNLESS(options.harmonics >= 0 && options.start_weight >= 1.0, options.harmonics,
                       options.start_weight);
  std::vector<double> phases;
  std::vector<Vec3> points;
  std::vector<Quat> quats;
  std::vector<std::size_t> starts;
  for (const ds::Demonstration& d : demos) {
    const std::size_t n = d.position.size();
    RTLPLAN_THROW_UNLESS(n >= 3, n);
    RTLPLAN_THROW_UNLESS(!options.full_pose || d.orientation.size() == n, d.orientation.size(), n);
    const double shift =
        options.align_phases && &d != &demos.front() ? PhaseShift(demos.front(), d) : 0.0;
    // One period: the last sample, at the first's phase, is dropped.
    starts.push_back(points.size());
    for (std::size_t i = 0; i + 1 < n; ++i) {
      phases.push_back(2 * kPi * (static_cast<double>(i) / static_cast<double>(n - 1) - shift));
      points.push_back(d.position[i]);
      if (options.full_pose) {
        const Eigen::Vector4d& q = d.orientation[i];
        quats.emplace_back(q[0], q[1], q[2], q[3]);
      }
    }
  }
  // The order: given, or the one that predicts held-out stretches best.
  FourierOrder chosen;
  if (options.harmonics > 0) {
    chosen.harmonics = options.harmonics;
    chosen.smoothing = std::max(0.0, options.smoothing);
  } else {
    const int per_period = static_cast<int>(demos.front().position.size()) - 1;
    const std::vector<double> even(points.size(), 1.0);
    // A seam where a demo's end misses its start by more than 5 mm is a jump no curve
    // predicts: the samples within a fold's length of it are fitted but not scored.
    std::vector<bool> scored(points.size(), true);
    for (std::size_t d = 0; d < demos.size(); ++d) {
      const auto& x = demos[d].position;
      if (!((x.back() - x.front()).norm() > 5e-3)) continue;
      const std::size_t m = x.size() - 1, edge = std::max<std::size_t>(1, (m + 39) / 40);
      for (std::size_t i = 0; i < m; ++i)
        if (i < edge || i + edge >= m) scored[starts[d] + i] = false;
    }
    chosen = ChooseFourierOrder(phases, points, even,
                                std::min(options.max_harmonics, std::max(2, per_period / 4)), 40,
                                scored);
  }
  // The curve of an order, each demo's start held along the path, so that its rollout
  // starts in phase; where that is not enough (a start nearest to another phase, or off
  // the curve by more than a fifth of its radius there, where the phase field's speed
  // factor α − 1 = −e·κ would make it crawl or race a while), held whole.
  const double period = MeanDuration(demos);
  ds::FourierCurve::Options o;
  o.gain = options.gain;
  o.look_ahead = options.look_ahead;
  auto curve = [&](int h, double smoothing) {
    RTLPLAN_THROW_UNLESS(h >= 1 && points.size() >= static_cast<std::size_t>(2 * h + 1), h,
                         points.size());
    o.harmonics = h;
    std::vector<Vec3> a, b;
    FitPinned(phases, points, h, smoothing, {}, 1.0, a, b);
    std::vector<bool> whole(starts.size(), false);
    for (int round = 0; round < 2; ++round) {
      const ds::FourierCurve plain(a, b, period, o);
      std::vector<Pin> pins;
      for (std::size_t d = 0; d < starts.size(); ++d) {
        if (whole[d]) {
          for (int axis = 0; axis < 3; ++axis) pins.push_back({starts[d], Vec3::Unit(axis)});
        } else {
          pins.push_back({starts[d], plain.Derivative(phases[starts[d]]).normalized()});
        }
      }
      FitPinned(phases, points, h, smoothing, pins, options.start_weight, a, b);
      if (round == 1) break;
      const ds::FourierCurve held(a, b, period, o);
      bool again = false;
      for (std::size_t d = 0; d < starts.size(); ++d) {
        const double phi = phases[starts[d]];
        const Vec3& x0 = points[starts[d]];
        const double off = std::remainder(held.ClosestPhase(x0) - phi, 2 * kPi);
        const auto per_period = static_cast<double>(demos[d].position.size() - 1);
        const Vec3 d1 = held.Derivative(phi);
        const Vec3 d2 = (held.Derivative(phi + 1e-4) - held.Derivative(phi - 1e-4)) / 2e-4;
        const double speed = d1.norm();
        const double bend = speed > 0 ? d1.cross(d2).norm() / (speed * speed * speed) : 1e300;
        if (std::abs(off) / (2 * kPi) * per_period > 0.05 ||
            (x0 - held.Position(phi)).norm() * bend > 0.2)
          whole[d] = again = true;
      }
      if (!again) break;
      FitPinned(phases, points, h, smoothing, {}, 1.0, a, b);
    }
    return ds::FourierCurve(std::move(a), std::move(b), period, o);
  };
  // Whether the phase field is well defined along the curve: each of its points, at 8
  // phases a sample, lies nearest to its own phase (within a tenth of a sample).
  const double sample = 2 * kPi / static_cast<double>(demos.front().position.size() - 1);
  auto unfolded = [&](const ds::FourierCurve& c) {
    const int m = static_cast<int>(std::ceil(8 * 2 * kPi / sample));
    for (int j = 0; j < m; ++j) {
      const double phi = 2 * kPi * j / m;
      if (std::abs(std::remainder(c.ClosestPhase(c.Position(phi)) - phi, 2 * kPi)) > 0.1 * sample)
        return false;
    }
    return true;
  };
  std::optional<ds::FourierCurve> fit;
  if (!chosen.chosen) {
    fit.emplace(curve(chosen.harmonics, chosen.smoothing));
  } else {
    // The best held-out order whose curve does not fold (at most 30 tried; else the best).
    for (std::size_t c = 0; c < chosen.ranked.size() && c < 30 && !fit; ++c) {
      const auto& candidate = chosen.ranked[c];
      ds::FourierCurve tried = curve(candidate.harmonics, candidate.smoothing);
      if (!unfolded(tried)) {
        ++chosen.folded;
        continue;
      }
      chosen.harmonics = candidate.harmonics;
      chosen.smoothing = candidate.smoothing;
      chosen.held_out = candidate.held_out;
      fit.emplace(std::move(tried));
    }
    if (!fit) fit.emplace(curve(chosen.ranked.front().harmonics, chosen.ranked.front().smoothing));
  }
  if (order) *order = chosen;
  const int h = chosen.harmonics;
  o.harmonics = h;
  if (!options.full_pose) return *fit;
  return ds::FourierCurve(
      fit->cosine_coefficients(), fit->sine_coefficients(), fit->period(), o,
      ds::FourierCurve::FitOrientation(phases, quats, h, options.orientation_gain));
}

double DistanceToDemos(const Vec3& x, const std::vector<ds::Demonstration>& demos) noexcept {
  double best = 1e300;
  for (const ds::Demonstration& d : demos) {
    const std::size_t n = d.position.size();
    for (std::size_t i = 0; i < n; ++i)
      best = std::min(best, SegmentDistance(x, d.position[i], d.position[(i + 1) % n]));
  }
  return best;
}

namespace {

// One period from each demo's start, time-aligned with the demo's samples: the RMSE
// against each demo, and the rollouts for the plot.
// Checks the arguments first (both evaluations start here).
void OnePeriod(const ds::NominalMotion& motion, const std::vector<ds::Demonstration>& demos,
               double period, const EvaluateOptions& options, MotionReport& r) {
  RTLPLAN_THROW_UNLESS(!demos.empty(), demos.size());
  RTLPLAN_THROW_UNLESS(options.periods >= 1 && options.steps_per_sample >= 1, options.periods,
                       options.steps_per_sample);
  auto field = [&](const Vec3& x) { return motion.Velocity(x); };
  const bool pose =
      motion.full_pose() && std::all_of(demos.begin(), demos.end(), [](const ds::Demonstration& d) {
        return d.orientation.size() == d.position.size();
      });
  for (const ds::Demonstration& d : demos) {
    const int n = static_cast<int>(d.position.size());
    const int k = options.steps_per_sample;
    const double h = period / ((n - 1) * k);
    std::vector<Vec3> path;
    if (pose) {
      // The pose together: RK4 on p with the twist's v, and q ← Exp(h ω̄) q with ω̄ the
      // twists' RK4 mean. It keeps q unit; without the dexp⁻¹ correction it is second
      // order in q, which at steps of 1/(steps_per_sample · n) of a period is far below
      // the figures judged (the pose rollout of a learned 7 → 6 field matches its own
      // RK4 reference to 0.2 mrad, full_pose_learn_test.cc).
      std::vector<Quat> turned;
      Vec3 x = d.position[0];
      const Eigen::Vector4d& q0 = d.orientation[0];
      Quat q(q0[0], q0[1], q0[2], q0[3]);
      path.push_back(x);
      turned.push_back(q);
      for (int s = 0; s < (n - 1) * k; ++s) {
        Vec3 v1, w1, v2, w2, v3, w3, v4, w4;
        motion.Twist(x, q, v1, w1);
        motion.Twist(x + 0.5 * h * v1, ExpMap(0.5 * h * w1) * q, v2, w2);
        motion.Twist(x + 0.5 * h * v2, ExpMap(0.5 * h * w2) * q, v3, w3);
        motion.Twist(x + h * v3, ExpMap(h * w3) * q, v4, w4);
        x += h / 6.0 * (v1 + 2.0 * v2 + 2.0 * v3 + v4);
        q = (ExpMap(h / 6.0 * (w1 + 2.0 * w2 + 2.0 * w3 + w4)) * q).normalized();
        path.push_back(x);
        turned.push_back(q);
      }
      double sum = 0;
      for (int i = 0; i < n; ++i) {
        const Eigen::Vector4d& o = d.orientation[static_cast<std::size_t>(i)];
        sum +=
            OrientationError(Quat(o[0], o[1], o[2], o[3]), turned[static_cast<std::size_t>(i * k)])
                .squaredNorm();
      }
      r.orientation_rmse.push_back(std::sqrt(sum / n));
    } else {
      path = ds::Rollout(field, d.position[0], h, (n - 1) * k);
    }
    double sum = 0;
    std::vector<Vec3> samples;
    for (int i = 0; i < n; ++i) {
      const Vec3& p = path[static_cast<std::size_t>(i * k)];
      sum += (p - d.position[static_cast<std::size_t>(i)]).squaredNorm();
      samples.push_back(p);
    }
    r.rmse.push_back(std::sqrt(sum / n));
    r.one_period.push_back(std::move(samples));
  }
}

// The pushed starts of both evaluations: `options.starts` points of `base` drawn at
// random, each pushed `options.perturbation` in a random direction.
std::vector<Vec3> PushedStarts(const ds::Demonstration& base, const EvaluateOptions& options) {
  std::mt19937_64 rng(options.seed);
  std::normal_distribution<double> normal(0, 1);
  std::vector<Vec3> out;
  for (int s = 0; s < options.starts; ++s) {
    Vec3 dir(normal(rng), normal(rng), normal(rng));
    dir.normalize();
    out.push_back(base.position[rng() % base.position.size()] + options.perturbation * dir);
  }
  return out;
}

}  // namespace

MotionReport EvaluateStroke(const ds::NominalMotion& motion,
                            const std::vector<ds::Demonstration>& demos,
                            const EvaluateOptions& options) {
  MotionReport r;
  r.open = true;
  RTLPLAN_THROW_UNLESS(!demos.empty(), demos.size());
  r.demo_period = MeanDuration(demos);
  OnePeriod(motion, demos, r.demo_period, options, r);
  auto field = [&](const Vec3& x) { return motion.Velocity(x); };
  // Where each demo ends (their mean): the stroke must come to rest there, from its
  // start and from pushed starts, within `periods` strokes' time.
  Vec3 end = Vec3::Zero();
  for (const ds::Demonstration& d : demos)
    end += d.position.back() / static_cast<double>(demos.size());
  const ds::Demonstration& base = demos[0];
  const int n = static_cast<int>(base.position.size());
  const int k = options.steps_per_sample;
  const double h = r.demo_period / ((n - 1) * k);
  const int steps = options.periods * (n - 1) * k;
  for (const ds::Demonstration& d : demos) {
    const Vec3 last = ds::Rollout(field, d.position[0], h, steps).back();
    r.end_error = std::max(r.end_error, last.allFinite() ? (last - end).norm() : 1e300);
  }
  double sum = 0;
  for (const Vec3& start : PushedStarts(base, options)) {
    const std::vector<Vec3> path = ds::Rollout(field, start, h, steps);
    const double off = path.back().allFinite() ? (path.back() - end).norm() : 1e300;
    if (off > 0.1) ++r.diverged;
    sum += std::min(off, 1.0);
    r.path_distance_max = std::max(r.path_distance_max, off);
    r.end_error = std::max(r.end_error, off);
    std::vector<Vec3> shown;
    for (int i = steps - (n - 1) * k; i <= steps; i += k)
      shown.push_back(path[static_cast<std::size_t>(i)]);
    r.perturbed.push_back(std::move(shown));
  }
  r.path_distance_mean = options.starts > 0 ? sum / options.starts : 0;
  r.period = r.demo_period;  // a stroke's duration: it runs once
  return r;
}

MotionReport EvaluateMotion(const ds::NominalMotion& motion,
                            const std::vector<ds::Demonstration>& demos,
                            const EvaluateOptions& options) {
  MotionReport r;
  RTLPLAN_THROW_UNLESS(!demos.empty(), demos.size());
  r.demo_period = MeanDuration(demos);
  const double period = motion.reference().period > 0 ? motion.reference().period : r.demo_period;
  auto field = [&](const Vec3& x) { return motion.Velocity(x); };
  OnePeriod(motion, demos, period, options, r);
  // Pushed starts: several periods, then the worst distance over the last one.
  const ds::Demonstration& base = demos[0];
  const int n = static_cast<int>(base.position.size());
  const int k = options.steps_per_sample;
  const double h = period / ((n - 1) * k);
  const int steps = options.periods * (n - 1) * k;
  double sum = 0;
  for (const Vec3& start : PushedStarts(base, options)) {
    const std::vector<Vec3> path = ds::Rollout(field, start, h, steps);
    double worst = 0;
    std::vector<Vec3> last;
    // At every RK4 step; beyond 2,000 samples only at the samples (each distance is a
    // pass over every demo's polyline: every step would make the check quadratic).
    const int stride = n > 2000 ? k : 1;
    for (int i = steps - (n - 1) * k; i <= steps; i += stride) {
      const Vec3& p = path[static_cast<std::size_t>(i)];
      worst = std::max(worst, p.allFinite() ? DistanceToDemos(p, demos) : 1e300);
      if ((i - steps) % k == 0) last.push_back(p);
    }
    if (worst > 0.1) ++r.diverged;
    sum += std::min(worst, 1.0);
    r.path_distance_max = std::max(r.path_distance_max, worst);
    r.perturbed.push_back(std::move(last));
  }
  r.path_distance_mean = options.starts > 0 ? sum / options.starts : 0;
  // The period of the cycle: from the first demo's start, the time of the closest
  // return to where it is after one period.
  r.period = CyclePeriod(field, base.position[0], h, (n - 1) * k);
  return r;
}

std::string FormatReport(const MotionReport& r) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(2);
  out << (r.open ? "one-stroke RMSE against each demo:" : "one-period RMSE against each demo:");
  for (const double e : r.rmse) out << " " << e * 1e3 << " mm";
  out << "\n";
  if (!r.orientation_rmse.empty()) {
    out << "orientation RMSE against each demo:";
    out.precision(4);
    for (const double e : r.orientation_rmse) out << " " << e << " rad";
    out.precision(2);
    out << "\n";
  }
  if (r.open) {
    out << "at rest at the stroke's end: within " << r.end_error * 1e3
        << " mm, from each demo's start and " << r.perturbed.size()
        << " pushed starts (mean of those " << r.path_distance_mean * 1e3 << " mm)";
    if (r.diverged > 0) out << " — " << r.diverged << " diverged";
    out << "\n";
    out.precision(3);
    out << "stroke " << r.demo_period << " s, run once\n";
    return out.str();
  }
  out << "pushed " << r.perturbed.size() << " starts: last-period distance to the demo path "
      << r.path_distance_mean * 1e3 << " mm mean, " << r.path_distance_max * 1e3 << " mm max";
  if (r.diverged > 0) out << " — " << r.diverged << " diverged";
  out << "\n";
  out.precision(3);
  out << "period " << r.period << " s (demos " << r.demo_period << " s)\n";
  return out.str();
}

plot::Figure PlotFigure(const ds::NominalMotion& motion,
                        const std::vector<ds::Demonstration>& demos, const MotionReport& report,
                        const std::string& title, double width_in) {
  // The plane: the two principal axes of the demo points.
  Vec3 mean = Vec3::Zero();
  std::size_t count = 0;
  for (const auto& d : demos) {
    for (const Vec3& p : d.position) mean += p;
    count += d.position.size();
  }
  mean /= static_cast<double>(std::max<std::size_t>(count, 1));
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& d : demos)
    for (const Vec3& p : d.position) cov += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  const Vec3 u = eig.eigenvectors().col(2), v = eig.eigenvectors().col(1);
  double umin = 1e300, umax = -1e300, vmin = 1e300, vmax = -1e300;
  for (const auto& d : demos) {
    for (const Vec3& p : d.position) {
      umin = std::min(umin, (p - mean).dot(u));
      umax = std::max(umax, (p - mean).dot(u));
      vmin = std::min(vmin, (p - mean).dot(v));
      vmax = std::max(vmax, (p - mean).dot(v));
    }
  }
  if (!(umax > umin)) umin = -0.1, umax = 0.1;
  if (!(vmax > vmin)) vmin = -0.1, vmax = 0.1;
  const double margin = 0.15 * std::max(umax - umin, vmax - vmin) + 0.01;
  umin -= margin;
  umax += margin;
  vmin -= margin;
  vmax += margin;
  plot::Size size;
  size.width = std::clamp(width_in, 2.0, 20.0) * 72.0;
  size.height = size.width * 0.8;
  size.font = size.width <= 4.5 * 72 ? 7.5 : 9.0;
  plot::Figure fig(size);
  fig.SetTitle(title);
  plot::Axes& a = fig.AddAxes();
  a.SetLabels("u: along the demos' widest spread (m)", "v: across it (m)");
  a.SetEqualAspect();
  a.SetXRange(umin, umax);
  a.SetYRange(vmin, vmax);
  a.SetLegend("outside");
  // Field arrows on a grid in the plane through the mean.
  const int grid = 18;
  double fmax = 1e-9;
  std::vector<std::pair<Vec3, Vec3>> arrows;
  for (int i = 0; i < grid; ++i) {
    for (int j = 0; j < grid; ++j) {
      const Vec3 p = mean + (umin + (i + 0.5) * (umax - umin) / grid) * u +
                     (vmin + (j + 0.5) * (vmax - vmin) / grid) * v;
      const Vec3 f = motion.Velocity(p);
      const Vec3 fp = f.dot(u) * u + f.dot(v) * v;
      if (!fp.allFinite()) continue;
      fmax = std::max(fmax, fp.norm());
      arrows.emplace_back(p, fp);
    }
  }
  const double cell = 0.8 * std::min(umax - umin, vmax - vmin) / grid;
  bool first = true;
  for (const auto& [p, f] : arrows) {
    const Vec3 q = p + f / fmax * cell;
    const double pu = (p - mean).dot(u), pv = (p - mean).dot(v);
    const double qu = (q - mean).dot(u), qv = (q - mean).dot(v);
    a.Line({pu, qu}, {pv, qv}, {"#bbbbbb", 0.6},
           first ? "the learned field (arrows: its direction)" : std::string());
    const double r = 0.08 * cell;
    a.Rect(qu - r, qv - r, qu + r, qv + r, {"#999999"}, {}, true);
    first = false;
  }
  auto polyline = [&](const std::vector<Vec3>& pts, const char* colour, double w,
                      const std::string& label) {
    std::vector<double> xs, ys;
    for (const Vec3& p : pts) {
      xs.push_back(p.allFinite() ? (p - mean).dot(u) : NAN);
      ys.push_back(p.allFinite() ? (p - mean).dot(v) : NAN);
    }
    a.Line(xs, ys, {colour, w}, label);
  };
  for (std::size_t i = 0; i < demos.size(); ++i)
    polyline(demos[i].position, "#444444", 1.6, i == 0 ? "demonstrations" : "");
  for (std::size_t i = 0; i < report.perturbed.size(); ++i)
    polyline(report.perturbed[i], "#e08020", 0.8, i == 0 ? "pushed starts, last period" : "");
  for (std::size_t i = 0; i < report.one_period.size(); ++i)
    polyline(report.one_period[i], "#2060d0", 1.0, i == 0 ? "one-period rollouts" : "");
  double worst_rmse = 0;
  for (const double e : report.rmse) worst_rmse = std::max(worst_rmse, e);
  std::ostringstream caption;
  caption.setf(std::ios::fixed);
  caption.precision(2);
  caption << "RMSE <= " << worst_rmse * 1e3
          << " mm, path distance <= " << report.path_distance_max * 1e3
          << " mm. The plane of the two axes along which the demos spread most, through their "
             "mean.";
  fig.SetCaption(caption.str());
  return fig;
}

std::string PlotSvg(const ds::NominalMotion& motion, const std::vector<ds::Demonstration>& demos,
                    const MotionReport& report, const std::string& title) {
  return PlotFigure(motion, demos, report, title, 7.0).Svg();
}

}  // namespace rtlplan::learn
