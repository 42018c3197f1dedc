#pragma once
/// @file
/// Random LTL formulas, as Spot's `randltl` makes them, for property tests and
/// benchmarks.
///
/// A formula of tree size n is drawn top-down: size 1 picks a proposition or a
/// constant; larger sizes pick an operator by weight among those that fit
/// (unary ones need n >= 2, binary ones n >= 3) and split the remaining size
/// uniformly between the operands. Weights of 0 switch an operator off. The
/// default weights are randltl's: propositions 3, everything else 1.
///
/// Deterministic for a given seed and options. Allocates: yes.
/// Throws: std::invalid_argument when no proposition is given or every weight of
/// a needed arity is 0.

#include <random>
#include <string>
#include <vector>

#include "rtlplan/logic/formula.h"

namespace rtlplan::logic {

struct RandomFormulaOptions {
  std::vector<std::string> aps = {"p0", "p1", "p2"};  ///< propositions to draw from
  int tree_size = 15;  ///< nodes of the formula before constructor normalisation
  // Weights of each leaf and operator.
  int w_ap = 3, w_true = 1, w_false = 1;
  int w_not = 1, w_x = 1, w_f = 1, w_g = 1;
  int w_and = 1, w_or = 1, w_implies = 1, w_equiv = 1, w_xor = 1;
  int w_u = 1, w_r = 1, w_w = 1, w_m = 1;

  /// Switches off X (for spin, which lacks it).
  RandomFormulaOptions& WithoutX() {
    w_x = 0;
    return *this;
  }
};

/// Draws one formula.
Formula RandomFormula(const RandomFormulaOptions& options, std::mt19937_64& rng);

/// The propositions p0 .. p{n-1}.
std::vector<std::string> NumberedAps(int n, const std::string& prefix = "p");

}  // namespace rtlplan::logic
