#pragma once
/// @file
/// A bound on the work an algorithm does on input from outside, counted in steps, not
/// seconds: the same input stops at the same step on every machine, so a result never
/// depends on the machine's speed. A step is the algorithm's unit of work (a BDD
/// operation, a pair of tableau terms, a pair of states compared), each a bounded
/// amount of time, so a budget of N steps bounds the time too.
///
/// The translator, the formula simplifier and the HOA reader take one (their options'
/// `max_work`); past its limit `Spend` throws `BudgetExceeded`, whose message names the
/// work, the limit and the option that raises it:
///
///     the translation needs more than 100,000,000 steps of work (its budget; --max-work
///     raises it)
///
/// Allocates: only to throw.  Throws: BudgetExceeded from Spend and ChargeWork, past the limit.
#include <cstdint>
#include <stdexcept>
#include <string>

namespace rtlplan {

/// Thrown when a WorkBudget runs out; a std::length_error, like the other size limits.
class BudgetExceeded : public std::length_error {
 public:
  using std::length_error::length_error;
};

class WorkBudget {
 public:
  /// `what` names the work ("the translation"), `option` what raises the limit
  /// ("--max-work").
  WorkBudget(std::uint64_t limit, std::string what, std::string option)
      : limit_(limit), what_(std::move(what)), option_(std::move(option)) {}

  /// Counts `steps`; throws BudgetExceeded once more than the limit were spent.
  void Spend(std::uint64_t steps = 1) {
    used_ += steps;
    if (used_ > limit_) [[unlikely]]
      Exceeded();
  }

  std::uint64_t used() const noexcept { return used_; }
  std::uint64_t limit() const noexcept { return limit_; }
  bool exhausted() const noexcept { return used_ > limit_; }

  /// The message BudgetExceeded carries.
  std::string Message() const;

 private:
  [[noreturn]] void Exceeded() const;

  std::uint64_t limit_ = 0;
  std::uint64_t used_ = 0;
  std::string what_, option_;
};

/// `n` with thousands separators: 100000000 -> "100,000,000".
std::string WithSeparators(std::uint64_t n);

namespace detail {
extern constinit thread_local WorkBudget* current_budget;
}  // namespace detail

/// The budget the calling thread's work is charged to, or nullptr: set by BudgetScope
/// around a piece of work, so that the layers below (BDD operations, the simplifier) are
/// charged without being handed the budget.
inline WorkBudget* CurrentBudget() noexcept { return detail::current_budget; }

/// Charges `steps` to the current budget, if there is one (see WorkBudget::Spend).
inline void ChargeWork(std::uint64_t steps = 1) {
  if (WorkBudget* b = detail::current_budget) b->Spend(steps);
}

/// Makes `budget` the calling thread's current budget until the scope ends (nullptr: no
/// budget), then restores the one before.
class BudgetScope {
 public:
  explicit BudgetScope(WorkBudget* budget) noexcept : before_(detail::current_budget) {
    detail::current_budget = budget;
  }
  ~BudgetScope() { detail::current_budget = before_; }
  BudgetScope(const BudgetScope&) = delete;
  BudgetScope& operator=(const BudgetScope&) = delete;

 private:
  WorkBudget* before_;
};

}  // namespace rtlplan
