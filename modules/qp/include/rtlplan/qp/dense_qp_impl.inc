// Implementation of DenseQp: a part of dense_qp.h, included at its end (templates live in
// headers), not a header of its own.
#include <algorithm>
#include <cmath>

namespace rtlplan::qp {

namespace detail {
inline constexpr double kFeasTol = 1e-12;  // violation accepted, relative to unit normals
inline constexpr double kPivotTol = 1e-12;
}  // namespace detail

template <int N, int M>
void DenseQp<N, M>::Build() noexcept {
  // Everything is kept full width (N) with zeros past n_, so that the vector
  // operations below have fixed sizes.
  count_ = 0;
  impossible_ = false;
  // The scaling depends on h and g only, which rarely change between ticks.
  if (!(h == cached_h_ && g == cached_g_)) {
    scale_.setZero();
    shift_.setZero();
    for (int j = 0; j < n_; ++j) {
      scale_[j] = 1.0 / std::sqrt(h[j]);
      shift_[j] = g[j] / h[j];
    }
    cached_h_ = h;
    cached_g_ = g;
  }
  // Whole fixed-size blocks (columns past n_ are scaled by 0), then the sides.
  const Eigen::Matrix<double, M, N> rows = a * scale_.asDiagonal();
  const Eigen::Matrix<double, M, 1> offsets = a * shift_;
  const Eigen::Matrix<double, M, 1> norms = rows.rowwise().norm();
  for (int i = 0; i < m_; ++i) {
    const double norm = norms[i];
    const double inv = norm > 0.0 ? 1.0 / norm : 0.0;
    for (int side = 0; side < 2; ++side) {
      const double bound = side == 0 ? lo[i] : hi[i];
      if (side == 0 ? !(bound > -kInf) : !(bound < kInf)) continue;
      const double sign = side == 0 ? 1.0 : -1.0;
      const double rhs = sign * (bound + offsets[i]);
      // 0 >= rhs: either always true (dropped) or never (kept with a zero normal).
      if (norm == 0.0) {
        if (rhs <= detail::kFeasTol) continue;
        impossible_ = true;
      }
      normal_.col(count_) = (sign * inv) * rows.row(i).transpose();
      rhs_[count_] = norm > 0.0 ? rhs * inv : rhs;
      constraint_source_[count_] = i;
      sign_[count_] = sign * inv;  // turns λ back into the multiplier of the original row
      ++count_;
    }
  }
  row_count_ = count_;
  for (int j = 0; j < n_; ++j) {
    bound_index_[j] = {-1, -1};
    for (int side = 0; side < 2; ++side) {
      const double bound = side == 0 ? lb[j] : ub[j];
      if (side == 0 ? !(bound > -kInf) : !(bound < kInf)) continue;
      const double sign = side == 0 ? 1.0 : -1.0;
      normal_.col(count_) = sign * Vec::Unit(j);  // written once, whole (docs/architecture.md §10)
      bound_var_[count_ - row_count_] = j;
      rhs_[count_] = sign * (bound + shift_[j]) / scale_[j];
      constraint_source_[count_] = m_ + j;
      sign_[count_] = sign / scale_[j];
      bound_index_[j][side] = count_;
      ++count_;
    }
  }
}

// Cholesky of the Gram matrix of the active normals from row `from` on (rows before
// it are kept); false if (numerically) singular.
template <int N, int M>
bool DenseQp<N, M>::Factor(int from) noexcept {
  const int k = active_count_;
  for (int i = from; i < k; ++i) {
    for (int j = 0; j <= i; ++j) {
      double s = normal_.col(active_[i]).dot(normal_.col(active_[j]));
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
      u_ = rhs_[0] * normal_.col(0);
      active_[0] = 0;
      lambda_[0] = rhs_[0];
      active_count_ = 1;
    }
    return SolveStatus::kSolved;
  }
  // count_ == 2
  const auto n0 = normal_.col(0), n1 = normal_.col(1);
  const double b0 = rhs_[0], b1 = rhs_[1], c = n0.dot(n1);
  auto ok = [&](const Vec& u, int j) {
    return normal_.col(j).dot(u) >= rhs_[j] - detail::kFeasTol;
  };
  if (b0 <= detail::kFeasTol && b1 <= detail::kFeasTol) return SolveStatus::kSolved;
  Vec u0 = Vec::Zero(), u1 = Vec::Zero();
  u0 = b0 * n0;
  u1 = b1 * n1;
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
      u_ = l0 * n0 + l1 * n1;
      active_ = {0, 1};
      lambda_[0] = l0;
      lambda_[1] = l1;
      active_count_ = 2;
      return SolveStatus::kSolved;
    }
  }
  return SolveStatus::kInfeasible;
}

// One row nᵀu >= b and bounds l <= u <= h: for a multiplier μ >= 0 of the row the
// minimiser is u(μ) = clamp(μn, l, h), and φ(μ) = nᵀu(μ) is piecewise linear and
// non-decreasing, so the smallest μ with φ(μ) >= b is found among the breakpoints.
template <int N, int M>
SolveStatus DenseQp<N, M>::SolveRowAndBox() noexcept {
  Vec l = Vec::Zero(), hb = Vec::Zero();
  for (int j = 0; j < n_; ++j) {
    const int lo_c = bound_index_[j][0], hi_c = bound_index_[j][1];
    l[j] = lo_c >= 0 ? rhs_[lo_c] : -kInf;
    hb[j] = hi_c >= 0 ? -rhs_[hi_c] : kInf;
    if (l[j] > hb[j] + detail::kFeasTol) return SolveStatus::kInfeasible;
    if (l[j] > hb[j]) l[j] = hb[j];
  }
  auto clamp_at = [&](double mu, Vec& out) {
    // Full width: past n_ the normal and both bounds are 0, so out is 0 there too.
    for (int j = 0; j < N; ++j) out[j] = std::clamp(mu * normal_(j, 0), l[j], hb[j]);
  };
  double mu = 0.0;
  if (row_count_ == 1) {
    const double b = rhs_[0];
    clamp_at(0.0, u_);
    double phi = normal_.col(0).dot(u_);
    if (phi < b - detail::kFeasTol) {
      // Breakpoints μ > 0, sorted (at most 2n, insertion sort).
      std::array<double, 2 * N> bp{};
      int count = 0;
      for (int j = 0; j < n_; ++j) {
        const double nj = normal_(j, 0);
        if (nj == 0.0) continue;
        for (const double edge : {l[j], hb[j]}) {
          if (std::isinf(edge)) continue;
          const double t = edge / nj;
          if (t <= 0.0) continue;
          int k = count++;
          while (k > 0 && bp[k - 1] > t) {
            bp[k] = bp[k - 1];
            --k;
          }
          bp[k] = t;
        }
      }
      double prev_mu = 0.0, prev_phi = phi;
      bool found = false;
      Vec w = Vec::Zero();
      for (int k = 0; k < count && !found; ++k) {
        clamp_at(bp[k], w);
        const double next_phi = normal_.col(0).dot(w);
        if (next_phi >= b) {
          mu = prev_mu + (b - prev_phi) * (bp[k] - prev_mu) / (next_phi - prev_phi);
          found = true;
        }
        prev_mu = bp[k];
        prev_phi = next_phi;
      }
      if (!found) {
        // Past the last breakpoint φ grows with slope Σ n_j² over the free components.
        clamp_at(prev_mu + 1.0, w);
        const double slope = normal_.col(0).dot(w) - prev_phi;
        if (!(slope > detail::kPivotTol)) return SolveStatus::kInfeasible;
        mu = prev_mu + (b - prev_phi) / slope;
      }
      clamp_at(mu, u_);
    }
  } else {
    clamp_at(0.0, u_);
  }
  // The working set: the row if its multiplier is positive, each clamped bound with
  // its multiplier ν = ±(u_j − μ n_j).
  active_count_ = 0;
  if (mu > 0.0) {
    active_[active_count_] = 0;
    lambda_[active_count_++] = mu;
  }
  for (int j = 0; j < n_; ++j) {
    const double free = row_count_ == 1 ? mu * normal_(j, 0) : 0.0;
    const double nu = u_[j] - free;
    if (nu == 0.0) continue;
    const int c = bound_index_[j][nu > 0.0 ? 0 : 1];
    if (c < 0) continue;
    if (active_count_ == n_) return SolveActiveSet();  // degenerate: let the general method decide
    active_[active_count_] = c;
    lambda_[active_count_++] = std::abs(nu);
  }
  return SolveStatus::kSolved;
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
      if (!Factor(worst)) {  // rows before the dropped one keep their factor
        active_count_ = 0;
        break;
      }
    }
    u_.setZero();
    for (int i = 0; i < active_count_; ++i) u_ += lambda_[i] * normal_.col(active_[i]);
  }
  iterations_ = 0;
  while (true) {
    // The most violated constraint.
    int p = -1;
    double worst = -detail::kFeasTol;
    std::uint64_t in_set = 0;
    for (int i = 0; i < active_count_; ++i) in_set |= std::uint64_t{1} << active_[i];
    for (int c = 0; c < row_count_; ++c) {
      if ((in_set >> c) & 1) continue;
      const double s = normal_.col(c).dot(u_) - rhs_[c];
      if (s < worst) {
        worst = s;
        p = c;
      }
    }
    for (int c = row_count_; c < count_; ++c) {  // bounds: ±u_j >= rhs
      if ((in_set >> c) & 1) continue;
      const int j = bound_var_[c - row_count_];
      const double s = normal_(j, c) * u_[j] - rhs_[c];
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
      for (int i = 0; i < k; ++i) v[i] = normal_.col(active_[i]).dot(normal_.col(p));
      if (k > 0) SolveGram(v, r);
      Vec z = Vec::Zero();
      z = normal_.col(p);
      for (int i = 0; i < k; ++i) z -= r[i] * normal_.col(active_[i]);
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
      const double zz = z.squaredNorm();
      const double slack = normal_.col(p).dot(u_) - rhs_[p];
      // With n constraints active z is 0 in exact arithmetic: only a dual step is
      // possible (a tiny round-off z must not add an (n+1)-th constraint).
      const double t2 = zz > detail::kPivotTol && k < n_ ? -slack / zz : kInf;
      if (t1 == kInf && t2 == kInf) return SolveStatus::kInfeasible;
      const double t = std::min(t1, t2);
      if (t2 < kInf) u_ += t * z;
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
  x = scale_.cwiseProduct(u_) - shift_;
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
  iterations_ = 0;
  Build();
  if (impossible_) {  // a constraint 0 >= rhs > 0: nothing satisfies it
    previous_count_ = 0;
    return SolveStatus::kInfeasible;
  }
  SolveStatus st = count_ <= 2       ? SolveClosedForm()
                   : row_count_ <= 1 ? SolveRowAndBox()
                                     : SolveActiveSet();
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
