// Parse an LTL spec, report mistakes with their place, simplify it, and check it
// on an ultimately periodic word.
#include <iostream>

#include "rtlplan/logic/parser.h"
#include "rtlplan/logic/printer.h"
#include "rtlplan/logic/simplify.h"
#include "rtlplan/logic/word.h"

using namespace rtlplan;

int main() {
  // A typo: the second G is missing its closing parenthesis.
  const logic::ParseResult bad = logic::Parse("G (hot -> stir) & G (!hot -> F press");
  std::cout << Render(bad.diagnostics, bad.input) << "\n";

  // The paper's Fig. 3 spec: stir while the pan is hot; otherwise press a button eventually.
  const logic::ParseResult r = logic::Parse("G(hot -> stir) & G(!hot -> F press)");
  if (!r.ok()) {
    std::cerr << Render(r.diagnostics, r.input);
    return 1;
  }
  const logic::Formula spec = logic::Simplify(r.formula);
  std::cout << "parsed:     " << logic::ToString(r.formula) << "\n"
            << "simplified: " << logic::ToString(spec) << "\n"
            << "for people: " << logic::ToString(spec, logic::Syntax::kUnicode) << "\n";

  // The pan is hot and the robot stirs, then it cools and the robot presses, forever.
  Result<logic::LassoWord> word = logic::ParseWord("hot & stir; cycle{press}");
  if (!word.ok()) return 1;
  std::cout << "satisfied by '" << logic::ToString(word.value()) << "': " << std::boolalpha
            << logic::Evaluate(spec, word.value()) << "\n";
  return bad.ok() ? 1 : 0;
}
