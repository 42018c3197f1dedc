#pragma once
// Reading what the verbs take from outside: files, and formulas given on the
// command line or one a line in files. Problems go to the error stream with
// their place; the functions return false when anything was wrong.
#include <cstdint>
#include <string>
#include <vector>

#include "commands.h"
#include "rtlplan/logic/formula.h"

namespace rtlplan::cli {

/// Reads a whole file ('-' is standard input), at most 64 MiB; a directory or a
/// device is refused with a message naming it.
bool ReadFileText(const std::string& path, Streams& s, std::string& text);

/// Parses `formulas` and every formula line of `files`; `texts`, if given,
/// receives each formula's source text, and `places` where it came from
/// ("file.ltl:12", "<formula 2>") for messages about it.
bool ReadFormulaInputs(const std::vector<std::string>& formulas,
                       const std::vector<std::string>& files, Streams& s,
                       std::vector<logic::Formula>& out, std::vector<std::string>* texts = nullptr,
                       std::vector<std::string>* places = nullptr);

/// A CLI11 check: a finite number in [lo, hi] (CLI11's Range lets NaN through).
CLI::Validator FiniteIn(double lo, double hi);

/// A CLI11 check: a whole number written in decimal, in [lo, hi] (CLI11's own conversion
/// wraps 9223372036854775808 and -1 for unsigned options).
CLI::Validator WholeIn(std::int64_t lo, std::int64_t hi);

/// A random seed: a whole number in [0, 2^63 - 1].
CLI::Validator Seed();

/// A path to write: not empty, no NUL byte.
CLI::Validator OutputPath();

/// The `--max-work STEPS` option: the work budget of `what` (core/budget.h), 1 to 10^12.
void AddMaxWork(CLI::App* command, std::uint64_t& max_work, const std::string& what);

}  // namespace rtlplan::cli
