#include "inputs.h"

#include <fstream>
#include <iostream>
#include <sstream>

#include "rtlplan/logic/parser.h"

namespace rtlplan::cli {

bool ReadFileText(const std::string& path, Streams& s, std::string& text) {
  std::ostringstream ss;
  if (path == "-") {
    ss << std::cin.rdbuf();
  } else {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
      s.err << path << ": error: cannot open the file\n";
      return false;
    }
    ss << in.rdbuf();
  }
  text = ss.str();
  return true;
}

bool ReadFormulaInputs(const std::vector<std::string>& formulas,
                       const std::vector<std::string>& files, Streams& s,
                       std::vector<logic::Formula>& out, std::vector<std::string>* texts) {
  bool ok = true;
  for (std::size_t i = 0; i < formulas.size(); ++i) {
    const std::string name =
        formulas.size() == 1 ? "<formula>" : "<formula " + std::to_string(i + 1) + ">";
    logic::ParseResult r = logic::Parse(formulas[i], {.source_name = name});
    s.err << Render(r.diagnostics, r.input);
    if (!r.ok()) {
      ok = false;
      continue;
    }
    out.push_back(r.formula);
    if (texts) texts->push_back(formulas[i]);
  }
  for (const std::string& file : files) {
    std::string text;
    if (!ReadFileText(file, s, text)) {
      ok = false;
      continue;
    }
    logic::ParseLinesResult r = logic::ParseLines(text, file == "-" ? "<stdin>" : file);
    s.err << Render(r.diagnostics, text);
    if (!r.ok()) ok = false;
    for (std::size_t i = 0; i < r.formulas.size(); ++i) {
      out.push_back(r.formulas[i]);
      if (texts) texts->push_back(std::string(SourceLine(text, r.lines[i])));
    }
  }
  return ok;
}

}  // namespace rtlplan::cli
