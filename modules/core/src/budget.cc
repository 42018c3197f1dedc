#include "rtlplan/core/budget.h"

namespace rtlplan {

namespace detail {
constinit thread_local WorkBudget* current_budget = nullptr;
}  // namespace detail

std::string WithSeparators(std::uint64_t n) {
  std::string digits = std::to_string(n);
  for (int i = static_cast<int>(digits.size()) - 3; i > 0; i -= 3) digits.insert(i, ",");
  return digits;
}

std::string WorkBudget::Message() const {
  return what_ + " needs more than " + WithSeparators(limit_) + " steps of work (its budget; " +
         option_ + " raises it)";
}

void WorkBudget::Exceeded() const { throw BudgetExceeded(Message()); }

}  // namespace rtlplan
