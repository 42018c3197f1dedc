#pragma once
// Reading what the verbs take from outside: files, and formulas given on the
// command line or one a line in files. Problems go to the error stream with
// their place; the functions return false when anything was wrong.
#include <string>
#include <vector>

#include "commands.h"
#include "rtlplan/logic/formula.h"

namespace rtlplan::cli {

/// Reads a whole file ('-' is standard input).
bool ReadFileText(const std::string& path, Streams& s, std::string& text);

/// Parses `formulas` and every formula line of `files`; `texts`, if given,
/// receives each formula's source text.
bool ReadFormulaInputs(const std::vector<std::string>& formulas,
                       const std::vector<std::string>& files, Streams& s,
                       std::vector<logic::Formula>& out, std::vector<std::string>* texts = nullptr);

}  // namespace rtlplan::cli
