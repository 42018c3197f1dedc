#pragma once
/// @file
/// A small dense QP solver for the motion planner's QPs (8) and (9) of the paper
/// (§IV-B): at most `kMaxVars` variables and `kMaxRows` one-sided constraints, a
/// diagonal Hessian, and data that change every tick.
///
///     minimise   ½ xᵀ diag(h) x + gᵀ x
///     subject to lo_i ≤ a_iᵀ x ≤ hi_i      (rows; ±inf for one-sided)
///                lb_j ≤ x_j ≤ ub_j         (bounds; ±inf for none)
///
/// Method: the problem is mapped to least-distance form (u = H^½ x + H^-½ g,
/// rows Mu ≥ d) and solved by Goldfarb and Idnani's dual active-set method,
/// warm-started from the previous working set. Closed forms: one constraint (the
/// projection), two constraints (four active sets), and one row with any bounds
/// (a breakpoint search on the row's multiplier). Status kInfeasible when the
/// constraints admit no point, kIterationLimit past `max_iterations` changes of
/// the working set (the result then is not to be used).
///
/// Sizes in the template arguments; storage is fixed-size, so `Solve` allocates
/// nothing and never throws. Setting up (`Resize`) checks its arguments.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <limits>

#include "rtlplan/core/error.h"

namespace rtlplan::qp {

enum class SolveStatus : std::uint8_t { kSolved, kInfeasible, kIterationLimit };

inline constexpr double kInf = std::numeric_limits<double>::infinity();

template <int kMaxVars, int kMaxRows>
class DenseQp {
 public:
  /// One-sided constraints after splitting rows and bounds: at most this many.
  static constexpr int kMaxConstraints = 2 * kMaxRows + 2 * kMaxVars;
  static_assert(kMaxConstraints <= 64, "the working set is tracked in a 64-bit mask");
  using Vec = Eigen::Matrix<double, kMaxVars, 1>;

  /// @throws std::invalid_argument when n or m exceed the capacity or are negative.
  explicit DenseQp(int n = kMaxVars, int m = 0) { Resize(n, m); }

  /// Sets the problem size; clears the data to h = 1, g = 0, no rows, no bounds.
  void Resize(int n, int m) {
    RTLPLAN_THROW_UNLESS(n >= 1 && n <= kMaxVars, n, kMaxVars);
    RTLPLAN_THROW_UNLESS(m >= 0 && m <= kMaxRows, m, kMaxRows);
    n_ = n;
    m_ = m;
    h.setOnes();
    g.setZero();
    a.setZero();
    lo.fill(-kInf);
    hi.fill(kInf);
    lb.fill(-kInf);
    ub.fill(kInf);
    active_count_ = 0;
    previous_count_ = 0;
    cached_h_.setZero();  // forces the scaling to be recomputed
    x.setZero();
  }

  // --- Data, updated in place every tick ------------------------------------------
  Vec h;  ///< Hessian diagonal, > 0
  Vec g;  ///< linear term
  /// Constraint rows. Entries past num_vars() or num_rows() must stay finite (Resize
  /// sets them to 0): the solver works on whole fixed-size blocks.
  Eigen::Matrix<double, kMaxRows, kMaxVars> a;
  Eigen::Matrix<double, kMaxRows, 1> lo, hi;  ///< row bounds
  Vec lb, ub;                                 ///< variable bounds

  // --- Results -----------------------------------------------------------------------
  Vec x;  ///< the minimiser (valid when Solve returned kSolved)

  int num_vars() const noexcept { return n_; }
  int num_rows() const noexcept { return m_; }
  int max_iterations = 100;  ///< working-set changes allowed per solve
  bool warm_start = true;    ///< start from the last solve's working set
  int iterations() const noexcept { return iterations_; }
  /// Constraints at their bound in the last solution: rows 0..m-1 as themselves,
  /// bounds as m + j.
  int num_active() const noexcept { return active_count_; }
  int active(int k) const noexcept { return constraint_source_[active_[k]]; }
  /// Lagrange multiplier of each row and bound (≥ 0 lower side, ≤ 0 upper side).
  double row_multiplier(int i) const noexcept { return row_mult_[i]; }
  double bound_multiplier(int j) const noexcept { return bound_mult_[j]; }

  /// Solves the QP. Real-time safe: no allocation, no exception.
  SolveStatus Solve() noexcept;

 private:
  using Mat = Eigen::Matrix<double, kMaxVars, kMaxVars>;
  static constexpr int kC = kMaxConstraints;

  void Build() noexcept;
  bool Factor(int from) noexcept;  // Gram matrix of the active normals, rows from..k-1
  void SolveGram(const double* rhs, double* out) const noexcept;
  SolveStatus SolveClosedForm() noexcept;
  SolveStatus SolveRowAndBox() noexcept;
  SolveStatus SolveActiveSet() noexcept;
  void Finish() noexcept;

  int n_ = 1, m_ = 0;
  // Least-distance form: normals (columns) and right-hand sides of one-sided constraints.
  Eigen::Matrix<double, kMaxVars, kC> normal_;
  std::array<double, kC> rhs_{};
  std::array<int, kC> constraint_source_{};  // row i or m + bound j
  std::array<double, kC> sign_{};            // +1 lower side, -1 upper side
  int count_ = 0;
  int row_count_ = 0;                          // constraints from rows come first, then bounds
  bool impossible_ = false;                    // a row with a zero normal and rhs > 0
  std::array<int, 2 * kMaxVars> bound_var_{};  // the variable of bound constraint c - row_count_
  std::array<std::array<int, 2>, kMaxVars> bound_index_{};  // bound j's lower/upper, or -1
  Vec scale_, shift_;                                       // x = scale ⊙ u - shift
  Vec cached_h_ = Vec::Zero(), cached_g_ = Vec::Zero();     // the h and g scale_ was made for
  Vec u_;
  // Working set.
  std::array<int, kMaxVars> active_{};
  std::array<double, kMaxVars> lambda_{};
  int active_count_ = 0;
  std::array<int, kMaxVars> previous_{};  // sources of the last working set
  int previous_count_ = 0;
  Eigen::Matrix<double, kMaxVars, kMaxVars> chol_;  // L of N_Aᵀ N_A
  int iterations_ = 0;
  std::array<double, kMaxRows> row_mult_{};
  std::array<double, kMaxVars> bound_mult_{};
};

}  // namespace rtlplan::qp

#include "rtlplan/qp/dense_qp_impl.inc"  // IWYU pragma: export
