#include "rtlplan/logic/random.h"

#include <stdexcept>
#include <utility>

namespace rtlplan::logic {
namespace {

template <class T>
const T& Pick(const std::vector<std::pair<int, T>>& choices, std::mt19937_64& rng) {
  int total = 0;
  for (const auto& [w, v] : choices) total += w;
  std::uniform_int_distribution<int> d(0, total - 1);
  int r = d(rng);
  for (const auto& [w, v] : choices) {
    if (r < w) return v;
    r -= w;
  }
  return choices.back().second;
}

class Generator {
 public:
  Generator(const RandomFormulaOptions& o, std::mt19937_64& rng) : o_(o), rng_(rng) {
    if (o.aps.empty()) throw std::invalid_argument("RandomFormula: no atomic propositions given");
    for (const std::string& ap : o.aps) leaves_.push_back(Formula::Ap(ap));
    auto add = [](auto& list, int w, Op op) {
      if (w > 0) list.emplace_back(w, op);
    };
    add(unary_, o.w_not, Op::kNot);
    add(unary_, o.w_x, Op::kX);
    add(unary_, o.w_f, Op::kF);
    add(unary_, o.w_g, Op::kG);
    add(binary_, o.w_and, Op::kAnd);
    add(binary_, o.w_or, Op::kOr);
    add(binary_, o.w_implies, Op::kImplies);
    add(binary_, o.w_equiv, Op::kEquiv);
    add(binary_, o.w_xor, Op::kXor);
    add(binary_, o.w_u, Op::kU);
    add(binary_, o.w_r, Op::kR);
    add(binary_, o.w_w, Op::kW);
    add(binary_, o.w_m, Op::kM);
    if (o.w_ap + o.w_true + o.w_false <= 0) {
      throw std::invalid_argument("RandomFormula: every leaf weight is 0");
    }
  }

  Formula Make(int size) {
    if (size <= 1 || (unary_.empty() && (binary_.empty() || size < 3))) return Leaf();
    // Operators that fit the size, by weight.
    std::vector<std::pair<int, Op>> fits = unary_;
    if (size >= 3) fits.insert(fits.end(), binary_.begin(), binary_.end());
    if (fits.empty()) return Leaf();
    const Op op = Pick(fits, rng_);
    if (Arity(op) == 1) return Formula::Make(op, {Make(size - 1)});
    std::uniform_int_distribution<int> split(1, size - 2);
    const int left = split(rng_);
    Formula a = Make(left);
    Formula b = Make(size - 1 - left);
    return Formula::Make(op, {std::move(a), std::move(b)});
  }

 private:
  Formula Leaf() {
    std::vector<std::pair<int, int>> kinds;
    if (o_.w_ap > 0) kinds.emplace_back(o_.w_ap, 0);
    if (o_.w_true > 0) kinds.emplace_back(o_.w_true, 1);
    if (o_.w_false > 0) kinds.emplace_back(o_.w_false, 2);
    const int kind = Pick(kinds, rng_);
    if (kind == 1) return Formula::True();
    if (kind == 2) return Formula::False();
    std::uniform_int_distribution<std::size_t> d(0, leaves_.size() - 1);
    return leaves_[d(rng_)];
  }

  const RandomFormulaOptions& o_;
  std::mt19937_64& rng_;
  std::vector<Formula> leaves_;
  std::vector<std::pair<int, Op>> unary_, binary_;
};

}  // namespace

Formula RandomFormula(const RandomFormulaOptions& options, std::mt19937_64& rng) {
  return Generator(options, rng).Make(options.tree_size);
}

std::vector<std::string> NumberedAps(int n, const std::string& prefix) {
  std::vector<std::string> out;
  for (int i = 0; i < n; ++i) out.push_back(prefix + std::to_string(i));
  return out;
}

}  // namespace rtlplan::logic
