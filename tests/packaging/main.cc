// Uses the installed headers and libraries the way a user would.
#include <iostream>

#include "rtlplan/logic/parser.h"
#include "rtlplan/logic/printer.h"
#include "rtlplan/logic/simplify.h"

int main() {
  const rtlplan::logic::ParseResult r = rtlplan::logic::Parse("G(h -> s) & G(h -> s)");
  if (!r.ok()) return 1;
  std::cout << rtlplan::logic::ToString(rtlplan::logic::Simplify(r.formula)) << "\n";
  return 0;
}
