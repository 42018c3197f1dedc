#pragma once
// Implementation of DenseQp (included from dense_qp.h; templates live in headers).
#include <algorithm>
#include <cmath>

#include "rtlplan/qp/dense_qp.h"

namespace rtlplan::qp {

namespace detail {
inline constexpr double kFeasTol = 1e-12;  // violation accepted, relative to unit normals
inline constexpr double kPivotTol = 1e-12;
}  // namespace detail

template <int N, int M>
void DenseQp<N, M>::Build() noexcept {
  count_ = 0;
  for (int j = 0; j < n_; ++j) {
    const double s = 1.0 / std::sqrt(h[j]);
    scale_[j] = s;
    shift_[j] = g[j] / h[j];
  }
  auto add = [&](const Vec& normal, double rhs, int source, double sign) {
    const double norm = normal.head(n_).norm();
    if (norm == 0.0) {
      // 0 >= rhs: either always true or never; never is recorded as an impossible row.
      if (rhs <= detail::kFeasTol) return;
    }
    const double inv = norm > 0.0 ? 1.0 / norm : 0.0;
    normal_.col(count_).head(n_) = normal.head(n_) * inv;
    rhs_[count_] = norm > 0.0 ? rhs * inv : rhs;
    constraint_source_[count_] = source;
    sign_[count_] = sign * inv;  // turns λ back into the multiplier of the original row
    ++count_;
  };
  Vec row = Vec::Zero();
  for (int i = 0; i < m_; ++i) {
    row.head(n_) = a.row(i).head(n_).transpose().cwiseProduct(scale_.head(n_));
    const double offset = a.row(i).head(n_).dot(shift_.head(n_));
    if (lo[i] > -kInf) add(row, lo[i] + offset, i, 1.0);
    if (hi[i] < kInf) add(-row, -hi[i] - offset, i, -1.0);
  }
  for (int j = 0; j < n_; ++j) {
    Vec e = Vec::Zero();
    e[j] = scale_[j];
    if (lb[j] > -kInf) add(e, lb[j] + shift_[j], m_ + j, 1.0);
    if (ub[j] < kInf) add(-e, -ub[j] - shift_[j], m_ + j, -1.0);
  }
}

// Cholesky of the Gram matrix of the active normals from row `from` on (rows before
// it are kept); false if (numerically) singular.
template <int N, int M>
bool DenseQp<N, M>::Factor(int from) noexcept {
  const int k = active_count_;
  for (int i = from; i < k; ++i) {
    for (int j = 0; j <= i; ++j) {
      double s = normal_.col(active_[i]).head(n_).dot(normal_.col(active_[j]).head(n_));
      for (int l = 0; l < j; ++l) s -= chol_(i, l) * chol_(j, l);
      if (i == j) {
        if (s <= detail::kPivotTol) return false;
        chol_(i, i) = std::sqrt(s);
      } else {
        chol_(i, j) = s / chol_(j, j);
      }
    }
  }
  return true;
}

template <int N, int M>
void DenseQp<N, M>::SolveGram(const double* rhs, double* out) const noexcept {
  const int k = active_count_;
  double y[N];
  for (int i = 0; i < k; ++i) {
    double s = rhs[i];
    for (int l = 0; l < i; ++l) s -= chol_(i, l) * y[l];
    y[i] = s / chol_(i, i);
  }
  for (int i = k - 1; i >= 0; --i) {
    double s = y[i];
    for (int l = i + 1; l < k; ++l) s -= chol_(l, i) * out[l];
    out[i] = s / chol_(i, i);
  }
}

// One or two constraints: the projection, or the best of four active sets.
template <int N, int M>
SolveStatus DenseQp<N, M>::SolveClosedForm() noexcept {
  u_.setZero();
  active_count_ = 0;
  if (count_ == 0) return SolveStatus::kSolved;
  if (count_ == 1) {
    if (rhs_[0] > 0.0) {
      u_.head(n_) = rhs_[0] * normal_.col(0).head(n_);
      active_[0] = 0;
      lambda_[0] = rhs_[0];
      active_count_ = 1;
    }
    return SolveStatus::kSolved;
  }
  // count_ == 2
  const auto n0 = normal_.col(0).head(n_), n1 = normal_.col(1).head(n_);
  const double b0 = rhs_[0], b1 = rhs_[1], c = n0.dot(n1);
  auto ok = [&](const Vec& u, int j) {
    return normal_.col(j).head(n_).dot(u.head(n_)) >= rhs_[j] - detail::kFeasTol;
  };
  if (b0 <= detail::kFeasTol && b1 <= detail::kFeasTol) return SolveStatus::kSolved;
  Vec u0 = Vec::Zero(), u1 = Vec::Zero();
  u0.head(n_) = b0 * n0;
  u1.head(n_) = b1 * n1;
  const bool s0 = b0 > 0.0 && ok(u0, 1), s1 = b1 > 0.0 && ok(u1, 0);
  if (s0 || s1) {
    const int pick = s0 && (!s1 || b0 * b0 <= b1 * b1) ? 0 : 1;
    u_ = pick == 0 ? u0 : u1;
    active_[0] = pick;
    lambda_[0] = pick == 0 ? b0 : b1;
    active_count_ = 1;
    return SolveStatus::kSolved;
  }
  const double det = 1.0 - c * c;
  if (det > detail::kPivotTol) {
    const double l0 = (b0 - c * b1) / det, l1 = (b1 - c * b0) / det;
    if (l0 >= 0.0 && l1 >= 0.0) {
      u_.head(n_) = l0 * n0 + l1 * n1;
      active_ = {0, 1};
      lambda_[0] = l0;
      lambda_[1] = l1;
      active_count_ = 2;
      return SolveStatus::kSolved;
    }
  }
  return SolveStatus::kInfeasible;
}

// Goldfarb–Idnani on the least-distance problem min ½|u|² s.t. n_jᵀu >= b_j.
template <int N, int M>
SolveStatus DenseQp<N, M>::SolveActiveSet() noexcept {
  u_.setZero();
  active_count_ = 0;
  // Warm start: the last working set, kept while its normals stay independent and
  // its multipliers non-negative.
  if (warm_start && previous_count_ > 0) {
    for (int k = 0; k < previous_count_; ++k) {
      for (int c = 0; c < count_; ++c) {
        const int id = constraint_source_[c] * 2 + (sign_[c] > 0 ? 0 : 1);
        if (id != previous_[k]) continue;
        active_[active_count_++] = c;
        if (!Factor(active_count_ - 1)) --active_count_;
        break;
      }
    }
    while (active_count_ > 0) {
      if (!Factor(0)) {
        active_count_ = 0;
        break;
      }
      double b[N];
      for (int i = 0; i < active_count_; ++i) b[i] = rhs_[active_[i]];
      SolveGram(b, lambda_.data());
      int worst = -1;
      for (int i = 0; i < active_count_; ++i) {
        if (lambda_[i] < 0.0 && (worst < 0 || lambda_[i] < lambda_[worst])) worst = i;
      }
      if (worst < 0) break;
      for (int i = worst; i + 1 < active_count_; ++i) active_[i] = active_[i + 1];
      --active_count_;
    }
    u_.setZero();
    for (int i = 0; i < active_count_; ++i)
      u_.head(n_) += lambda_[i] * normal_.col(active_[i]).head(n_);
  }
  iterations_ = 0;
  while (true) {
    // The most violated constraint.
    int p = -1;
    double worst = -detail::kFeasTol;
    std::uint64_t in_set = 0;
    for (int i = 0; i < active_count_; ++i) in_set |= std::uint64_t{1} << active_[i];
    for (int c = 0; c < count_; ++c) {
      if ((in_set >> c) & 1) continue;
      const double s = normal_.col(c).head(n_).dot(u_.head(n_)) - rhs_[c];
      if (s < worst) {
        worst = s;
        p = c;
      }
    }
    if (p < 0) return SolveStatus::kSolved;
    double lambda_p = 0.0;
    while (true) {
      if (++iterations_ > max_iterations) return SolveStatus::kIterationLimit;
      const int k = active_count_;
      double v[N], r[N];
      for (int i = 0; i < k; ++i)
        v[i] = normal_.col(active_[i]).head(n_).dot(normal_.col(p).head(n_));
      if (k > 0) SolveGram(v, r);
      Vec z = Vec::Zero();
      z.head(n_) = normal_.col(p).head(n_);
      for (int i = 0; i < k; ++i) z.head(n_) -= r[i] * normal_.col(active_[i]).head(n_);
      // Dual step: the first multiplier to reach zero.
      double t1 = kInf;
      int drop = -1;
      for (int i = 0; i < k; ++i) {
        if (r[i] > detail::kPivotTol) {
          const double ratio = lambda_[i] / r[i];
          if (ratio < t1) {
            t1 = ratio;
            drop = i;
          }
        }
      }
      // Primal step: to the constraint's boundary.
      const double zz = z.head(n_).squaredNorm();
      const double slack = normal_.col(p).head(n_).dot(u_.head(n_)) - rhs_[p];
      const double t2 = zz > detail::kPivotTol ? -slack / zz : kInf;
      if (t1 == kInf && t2 == kInf) return SolveStatus::kInfeasible;
      const double t = std::min(t1, t2);
      if (t2 < kInf) u_.head(n_) += t * z.head(n_);
      for (int i = 0; i < k; ++i) lambda_[i] -= t * r[i];
      lambda_p += t;
      if (t2 <= t1) {
        active_[active_count_] = p;
        lambda_[active_count_] = lambda_p;
        ++active_count_;
        if (!Factor(active_count_ - 1)) {  // numerically dependent: undo, call it infeasible
          --active_count_;
          return SolveStatus::kInfeasible;
        }
        break;
      }
      for (int i = drop; i + 1 < k; ++i) {
        active_[i] = active_[i + 1];
        lambda_[i] = lambda_[i + 1];
      }
      --active_count_;
      Factor(drop);  // rows before the dropped one keep their factor
    }
  }
}

template <int N, int M>
void DenseQp<N, M>::Finish() noexcept {
  x.head(n_) = scale_.head(n_).cwiseProduct(u_.head(n_)) - shift_.head(n_);
  for (int i = 0; i < m_; ++i) row_mult_[i] = 0.0;
  for (int j = 0; j < n_; ++j) bound_mult_[j] = 0.0;
  previous_count_ = active_count_;
  for (int i = 0; i < active_count_; ++i) {
    const int c = active_[i];
    const double mu = lambda_[i] * sign_[c];
    const int src = constraint_source_[c];
    if (src < m_) {
      row_mult_[src] += mu;
    } else {
      bound_mult_[src - m_] += mu;
    }
    previous_[i] = src * 2 + (sign_[c] > 0 ? 0 : 1);
  }
}

template <int N, int M>
SolveStatus DenseQp<N, M>::Solve() noexcept {
  for (int j = 0; j < n_; ++j) {
    if (!(h[j] > 0.0)) return SolveStatus::kInfeasible;  // not a strictly convex problem
  }
  Build();
  // A constraint 0 >= rhs > 0 was recorded with a zero normal: nothing satisfies it.
  for (int c = 0; c < count_; ++c) {
    if (normal_.col(c).head(n_).squaredNorm() == 0.0) {
      previous_count_ = 0;
      return SolveStatus::kInfeasible;
    }
  }
  SolveStatus st = count_ <= 2 ? SolveClosedForm() : SolveActiveSet();
  if (st == SolveStatus::kIterationLimit && warm_start && previous_count_ > 0) {
    previous_count_ = 0;  // a bad warm start: try once more from scratch
    st = SolveActiveSet();
  }
  if (st != SolveStatus::kSolved) {
    previous_count_ = 0;
    return st;
  }
  Finish();
  return st;
}

}  // namespace rtlplan::qp
