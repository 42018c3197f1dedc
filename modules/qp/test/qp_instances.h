#pragma once
// The six closed-loop instance sets of docs/qp.md §3, regenerated from seeds:
// each set is 50 episodes × 200 consecutive 1 kHz ticks of a simulated controller
// (x ← x + dt·(f + v*)), so consecutive QPs are correlated as a controller's are.
//
//   (a0) QP (9): v ∈ R³, the STL CBF row only
//   (a)  (a0) + |v_i| ≤ vmax, vmax ~ U[0.4, 1]
//   (b)  QP (8): (v, η) ∈ R⁴, sphere CBF + relaxed CLF, λ = 10
//   (c)  (b) + 5 half-space CBFs
//   (d)  6-D (8): (v_lin, v_ang, η) ∈ R⁷; CLF on the 6-D error, sphere CBF, 3 position
//        planes, 2 orientation half-spaces
//   (e)  (d) + |v_lin,i| ≤ 0.12 m/s, |v_ang,i| ≤ 0.4 rad/s
//
// Shared by the QP tests (KKT on every instance, warm = cold) and the benchmark.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "rtlplan/qp/dense_qp.h"

namespace rtlplan::qp::test {

struct ClosedLoopInstance {
  int n = 0, m = 0;
  Eigen::Matrix<double, 7, 1> h, g, lb, ub;
  Eigen::Matrix<double, 7, 7> a;
  Eigen::Matrix<double, 7, 1> lo, hi;

  template <class Qp>
  void LoadInto(Qp& q) const noexcept {
    for (int j = 0; j < n; ++j) {
      q.h[j] = h[j];
      q.g[j] = g[j];
      q.lb[j] = lb[j];
      q.ub[j] = ub[j];
    }
    for (int i = 0; i < m; ++i) {
      for (int j = 0; j < n; ++j) q.a(i, j) = a(i, j);
      q.lo[i] = lo[i];
      q.hi[i] = hi[i];
    }
  }
};

inline const char* InstanceSetName(char set) {
  switch (set) {
    case '0':
      return "a0";
    case 'a':
      return "a";
    case 'b':
      return "b";
    case 'c':
      return "c";
    case 'd':
      return "d";
    default:
      return "e";
  }
}

namespace detail {

using V3 = Eigen::Vector3d;

inline V3 RandomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0, 1);
  V3 v;
  do v = V3(n(rng), n(rng), n(rng));
  while (v.norm() < 1e-6);
  return v.normalized();
}

inline double Uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

inline ClosedLoopInstance Blank(int n, int m) {
  ClosedLoopInstance x;
  x.n = n;
  x.m = m;
  x.h.setZero();
  x.g.setZero();
  x.lb.setConstant(-kInf);
  x.ub.setConstant(kInf);
  x.a.setZero();
  x.lo.setConstant(-kInf);
  x.hi.setConstant(kInf);
  return x;
}

// One episode of (a0)/(a); false if a QP was infeasible (the episode is redrawn).
inline bool ReachEpisode(bool box, std::mt19937_64& rng, std::vector<ClosedLoopInstance>& out) {
  V3 x;
  for (int i = 0; i < 3; ++i) x[i] = Uniform(rng, -0.3, 0.3);
  const V3 goal = x + RandomUnit(rng) * Uniform(rng, 0.1, 0.4);
  V3 wipe;
  for (int i = 0; i < 3; ++i) wipe[i] = Uniform(rng, -0.3, 0.3);
  const double eps = 0.02, alpha = 5.0, k = Uniform(rng, 0.5, 2.0);
  const double d0 = (x - goal).norm(), t_star = d0 / Uniform(rng, 0.1, 0.3);
  const double vmax = box ? Uniform(rng, 0.4, 1.0) : kInf;
  const double t0 = Uniform(rng, 0.0, 1.2 * t_star);
  const double decay = 1.0 - std::exp(-t_star);
  DenseQp<3, 1> q(3, 1);
  q.warm_start = false;
  std::vector<ClosedLoopInstance> episode;
  auto tick = [&](double t, double dt, bool record) {
    V3 f = -k * (x - wipe);
    if (f.norm() > 0.5) f *= 0.5 / f.norm();
    const double gamma = t < t_star ? d0 * d0 * (std::exp(-t) - std::exp(-t_star)) / decay : 0.0;
    const double gamma_dot = t < t_star ? -d0 * d0 * std::exp(-t) / decay : 0.0;
    const V3 grad = -2.0 * (x - goal);
    const double b = eps * eps - (x - goal).squaredNorm() + gamma;
    ClosedLoopInstance inst = Blank(3, 1);
    inst.h.head(3).setConstant(2.0);
    inst.a.row(0).head(3) = grad.transpose();
    inst.lo[0] = -alpha * b - gamma_dot - grad.dot(f);
    if (box) {
      inst.lb.head(3).setConstant(-vmax);
      inst.ub.head(3).setConstant(vmax);
    }
    q.Resize(3, 1);
    inst.LoadInto(q);
    if (q.Solve() != SolveStatus::kSolved) return false;
    if (record) episode.push_back(inst);
    x += dt * (f + q.x);
    return true;
  };
  double t = 0.0;
  for (; t < t0; t += 0.002) {
    if (!tick(t, 0.002, false)) return false;
  }
  for (int i = 0; i < 200; ++i, t += 0.001) {
    if (!tick(t, 0.001, true)) return false;
  }
  out.insert(out.end(), episode.begin(), episode.end());
  return true;
}

// One episode of (b)–(e): track a periodic wiping circle (and, in 6-D, a sinusoidal
// orientation) under model mismatch, with barriers placed across the path ahead.
inline bool TrackEpisode(char set, std::mt19937_64& rng, std::vector<ClosedLoopInstance>& out) {
  const bool six = set == 'd' || set == 'e';
  const int n = six ? 7 : 4;
  const int planes = set == 'b' ? 0 : set == 'c' ? 5 : 3;
  const int orientation_planes = six ? 2 : 0;
  const int m = 2 + planes + orientation_planes;
  const V3 center(Uniform(rng, -0.1, 0.1), Uniform(rng, -0.1, 0.1), Uniform(rng, -0.1, 0.1));
  const V3 e1 = RandomUnit(rng);
  const V3 e2 = e1.cross(RandomUnit(rng)).normalized();
  const double radius = Uniform(rng, 0.05, 0.2), omega = Uniform(rng, 0.5, 2.0);
  const double phase = Uniform(rng, 0.0, 2 * M_PI);
  V3 amp, omega_o, phase_o;
  for (int i = 0; i < 3; ++i) {
    amp[i] = Uniform(rng, 0.1, 0.3);
    omega_o[i] = Uniform(rng, 0.5, 2.0);
    phase_o[i] = Uniform(rng, 0.0, 2 * M_PI);
  }
  auto target = [&](double t) {
    return V3(center +
              radius * (std::cos(omega * t + phase) * e1 + std::sin(omega * t + phase) * e2));
  };
  auto target_dot = [&](double t) {
    return V3(radius * omega *
              (-std::sin(omega * t + phase) * e1 + std::cos(omega * t + phase) * e2));
  };
  auto angle = [&](double t) {
    V3 r;
    for (int i = 0; i < 3; ++i) r[i] = amp[i] * std::sin(omega_o[i] * t + phase_o[i]);
    return r;
  };
  auto angle_dot = [&](double t) {
    V3 r;
    for (int i = 0; i < 3; ++i) r[i] = amp[i] * omega_o[i] * std::cos(omega_o[i] * t + phase_o[i]);
    return r;
  };
  const double kf = Uniform(rng, 1.0, 5.0);
  const V3 bias = RandomUnit(rng) * Uniform(rng, 0.0, 0.05);
  const V3 bias_o = RandomUnit(rng) * Uniform(rng, 0.0, 0.1);
  V3 x = target(0.0) + RandomUnit(rng) * Uniform(rng, 0.0, 0.08);
  V3 th = angle(0.0);
  if (six) th += RandomUnit(rng) * Uniform(rng, 0.0, 0.08);
  // The sphere: on the path a little ahead, slightly off it; the start outside.
  const double rs = Uniform(rng, 0.02, 0.08);
  const V3 sphere = target(Uniform(rng, 0.05, 0.4)) + RandomUnit(rng) * Uniform(rng, 0.0, 0.5 * rs);
  if ((x - sphere).norm() < rs + 0.005) return false;
  // Half-spaces through points the path reaches inside the window, start inside.
  std::vector<std::pair<V3, double>> cuts;  // nᵀp ≥ d, on position or on angles
  for (int i = 0; i < planes + orientation_planes; ++i) {
    const bool on_angles = i >= planes;
    const double tau = Uniform(rng, 0.0, on_angles ? 1.0 : 0.3);
    const V3 p = on_angles ? angle(tau) : target(tau);
    const V3& now = on_angles ? th : x;
    V3 normal = RandomUnit(rng);
    if (normal.dot(now - p) < 0) normal = -normal;
    if (normal.dot(now - p) < 0.005) return false;
    cuts.emplace_back(normal, normal.dot(p));
  }
  const double alpha_v = 20.0, alpha_b = 5.0, lambda = 10.0;
  DenseQp<7, 7> q(n, m);
  q.warm_start = false;
  std::vector<ClosedLoopInstance> episode;
  for (int k = 0; k < 200; ++k) {
    const double t = 0.001 * k;
    const V3 xs = target(t), xs_dot = target_dot(t);
    const V3 f = xs_dot + kf * (xs - x) + bias;
    const V3 ths = angle(t), ths_dot = angle_dot(t);
    const V3 f_o = ths_dot + kf * (ths - th) + bias_o;
    ClosedLoopInstance inst = Blank(n, m);
    inst.h.head(n - 1).setConstant(2.0);
    inst.h[n - 1] = 2.0 * lambda;
    // CLF: 2eᵀ(f − ẋ* + v) ≤ −α V + η.
    const V3 e = x - xs, e_o = th - ths;
    double v = e.squaredNorm();
    double drift = 2.0 * e.dot(f - xs_dot);
    inst.a.row(0).head(3) = 2.0 * e.transpose();
    if (six) {
      v += e_o.squaredNorm();
      drift += 2.0 * e_o.dot(f_o - ths_dot);
      inst.a.row(0).segment(3, 3) = 2.0 * e_o.transpose();
    }
    inst.a(0, n - 1) = -1.0;
    inst.hi[0] = -alpha_v * v - drift;
    // Sphere: B = ‖x − c‖² − r², ∂Bᵀ(f + v) ≥ −α B.
    const V3 gs = 2.0 * (x - sphere);
    inst.a.row(1).head(3) = gs.transpose();
    inst.lo[1] = -alpha_b * ((x - sphere).squaredNorm() - rs * rs) - gs.dot(f);
    for (int i = 0; i < static_cast<int>(cuts.size()); ++i) {
      const bool on_angles = i >= planes;
      const auto& [normal, d] = cuts[static_cast<std::size_t>(i)];
      const V3& now = on_angles ? th : x;
      const V3& flow = on_angles ? f_o : f;
      inst.a.row(2 + i).segment(on_angles ? 3 : 0, 3) = normal.transpose();
      inst.lo[2 + i] = -alpha_b * (normal.dot(now) - d) - normal.dot(flow);
    }
    if (set == 'e') {
      inst.lb.head(3).setConstant(-0.12);
      inst.ub.head(3).setConstant(0.12);
      inst.lb.segment(3, 3).setConstant(-0.4);
      inst.ub.segment(3, 3).setConstant(0.4);
    }
    q.Resize(n, m);
    inst.LoadInto(q);
    if (q.Solve() != SolveStatus::kSolved) return false;
    episode.push_back(inst);
    x += 0.001 * (f + q.x.head(3));
    if (six) th += 0.001 * (f_o + q.x.segment(3, 3));
  }
  out.insert(out.end(), episode.begin(), episode.end());
  return true;
}

}  // namespace detail

/// The 10,000 instances of a set ('0' for (a0), else 'a'..'e'), seed 1001..1006.
/// `redrawn` (optional) receives the number of episodes discarded as infeasible.
inline std::vector<ClosedLoopInstance> ClosedLoopInstances(char set, int* redrawn = nullptr) {
  const std::uint64_t seed = set == '0' ? 1001 : 1002 + static_cast<std::uint64_t>(set - 'a');
  std::mt19937_64 rng(seed);
  std::vector<ClosedLoopInstance> out;
  out.reserve(10000);
  int discarded = 0;
  while (out.size() < 10000) {
    const bool ok = set == '0' || set == 'a' ? detail::ReachEpisode(set == 'a', rng, out)
                                             : detail::TrackEpisode(set, rng, out);
    discarded += !ok;
  }
  if (redrawn) *redrawn = discarded;
  return out;
}

}  // namespace rtlplan::qp::test
