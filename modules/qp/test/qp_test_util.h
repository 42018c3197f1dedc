#pragma once
// Independent answers for the QP tests: the KKT conditions, and brute-force
// enumeration of active sets on small problems.
#include <Eigen/Dense>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "rtlplan/qp/dense_qp.h"

namespace rtlplan::qp::test {

// A one-sided constraint cᵀx >= d, as the brute force sees them.
struct Half {
  Eigen::VectorXd c;
  double d;
};

template <class Qp>
std::vector<Half> Halves(const Qp& q) {
  std::vector<Half> out;
  const int n = q.num_vars();
  for (int i = 0; i < q.num_rows(); ++i) {
    const Eigen::VectorXd a = q.a.row(i).head(n).transpose();
    if (q.lo[i] > -kInf) out.push_back({a, q.lo[i]});
    if (q.hi[i] < kInf) out.push_back({-a, -q.hi[i]});
  }
  for (int j = 0; j < n; ++j) {
    Eigen::VectorXd e = Eigen::VectorXd::Zero(n);
    e[j] = 1;
    if (q.lb[j] > -kInf) out.push_back({e, q.lb[j]});
    if (q.ub[j] < kInf) out.push_back({-e, -q.ub[j]});
  }
  return out;
}

// Largest KKT residual of (x, multipliers) for the QP: primal feasibility, dual
// feasibility (sign), complementarity and stationarity, all scaled to unit rows.
template <class Qp>
double KktResidual(const Qp& q) {
  const int n = q.num_vars();
  const Eigen::VectorXd x = q.x.head(n);
  Eigen::VectorXd grad = q.h.head(n).cwiseProduct(x) + q.g.head(n);
  double worst = 0;
  auto upd = [&](double v) { worst = std::max(worst, std::abs(v)); };
  for (int i = 0; i < q.num_rows(); ++i) {
    const Eigen::VectorXd a = q.a.row(i).head(n).transpose();
    const double an = std::max(1e-300, a.norm());
    const double ax = a.dot(x), mu = q.row_multiplier(i);
    if (q.lo[i] > -kInf) upd(std::min(0.0, ax - q.lo[i]) / an);
    if (q.hi[i] < kInf) upd(std::min(0.0, q.hi[i] - ax) / an);
    if (mu > 0) upd(mu * an * (ax - q.lo[i]) / an);  // complementarity (scaled)
    if (mu < 0) upd(mu * an * (q.hi[i] - ax) / an);
    if (mu > 0 && q.lo[i] == -kInf) upd(mu);
    if (mu < 0 && q.hi[i] == kInf) upd(mu);
    grad -= mu * a;
  }
  for (int j = 0; j < n; ++j) {
    const double mu = q.bound_multiplier(j);
    if (q.lb[j] > -kInf) upd(std::min(0.0, x[j] - q.lb[j]));
    if (q.ub[j] < kInf) upd(std::min(0.0, q.ub[j] - x[j]));
    if (mu > 0) upd(mu * (x[j] - q.lb[j]));
    if (mu < 0) upd(mu * (q.ub[j] - x[j]));
    grad[j] -= mu;
  }
  upd(grad.cwiseQuotient(q.h.head(n).cwiseSqrt()).norm());
  return worst;
}

// Brute force: every subset of the constraints as equalities (in least-distance form),
// keeping the feasible KKT points; the optimum is the best of them. nullopt = infeasible.
template <class Qp>
std::optional<Eigen::VectorXd> BruteForce(const Qp& q) {
  const int n = q.num_vars();
  const std::vector<Half> hs = Halves(q);
  const int m = static_cast<int>(hs.size());
  const Eigen::VectorXd s = q.h.head(n).cwiseSqrt().cwiseInverse();
  const Eigen::VectorXd shift = q.g.head(n).cwiseQuotient(q.h.head(n));
  std::optional<Eigen::VectorXd> best;
  double best_obj = kInf;
  for (std::uint32_t mask = 0; mask < (1u << m); ++mask) {
    if (std::popcount(mask) > n) continue;
    std::vector<int> idx;
    for (int i = 0; i < m; ++i) {
      if ((mask >> i) & 1) idx.push_back(i);
    }
    const int k = static_cast<int>(idx.size());
    Eigen::MatrixXd N(n, k);
    Eigen::VectorXd b(k);
    for (int i = 0; i < k; ++i) {
      N.col(i) = hs[idx[i]].c.cwiseProduct(s);
      b[i] = hs[idx[i]].d + hs[idx[i]].c.dot(shift);
    }
    Eigen::VectorXd u = Eigen::VectorXd::Zero(n);
    if (k > 0) {
      const Eigen::MatrixXd G = N.transpose() * N;
      Eigen::FullPivLU<Eigen::MatrixXd> lu(G);
      if (lu.rank() < k) continue;
      const Eigen::VectorXd lam = lu.solve(b);
      if ((lam.array() < -1e-10).any()) continue;
      u = N * lam;
    }
    const Eigen::VectorXd x = s.cwiseProduct(u) - shift;
    bool feasible = true;
    for (const Half& hf : hs) {
      if (hf.c.dot(x) < hf.d - 1e-9 * std::max(1.0, hf.c.norm())) feasible = false;
    }
    if (!feasible) continue;
    const double obj = 0.5 * u.squaredNorm();
    if (obj < best_obj) {
      best_obj = obj;
      best = x;
    }
  }
  return best;
}

// max(1, |x|, |multipliers|): the scale of an answer, for relative tolerances.
template <class Qp>
double Magnitude(const Qp& q) {
  double m = std::max(1.0, q.x.head(q.num_vars()).cwiseAbs().maxCoeff());
  for (int i = 0; i < q.num_rows(); ++i) m = std::max(m, std::abs(q.row_multiplier(i)));
  for (int j = 0; j < q.num_vars(); ++j) m = std::max(m, std::abs(q.bound_multiplier(j)));
  return m;
}

// The instance and the answer, for failure messages.
template <class Qp>
std::string Describe(const Qp& q) {
  std::ostringstream out;
  const int n = q.num_vars();
  out << "n=" << n << " m=" << q.num_rows() << "\nh=" << q.h.head(n).transpose()
      << "\ng=" << q.g.head(n).transpose() << "\n";
  for (int i = 0; i < q.num_rows(); ++i) {
    out << "row " << i << ": " << q.lo[i] << " <= " << q.a.row(i).head(n) << " . x <= " << q.hi[i]
        << "   mu=" << q.row_multiplier(i) << "\n";
  }
  out << "lb=" << q.lb.head(n).transpose() << "\nub=" << q.ub.head(n).transpose()
      << "\nx=" << q.x.head(n).transpose() << "\nactive=" << q.num_active();
  return out.str();
}

}  // namespace rtlplan::qp::test
