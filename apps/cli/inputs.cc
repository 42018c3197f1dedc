#include "inputs.h"

#include <cmath>

#include <fstream>
#include <iostream>
#include <sstream>

#include "rtlplan/core/file.h"
#include "rtlplan/logic/parser.h"

namespace rtlplan::cli {

bool ReadFileText(const std::string& path, Streams& s, std::string& text) {
  constexpr std::size_t kMax = std::size_t{64} << 20;
  if (path == "-") {
    text.clear();
    char buffer[65536];
    while (std::cin) {
      std::cin.read(buffer, sizeof buffer);
      text.append(buffer, static_cast<std::size_t>(std::cin.gcount()));
      if (text.size() > kMax) {
        s.err << "<stdin>: error: more than " << kMax << " bytes; not read\n";
        return false;
      }
    }
    return true;
  }
  std::vector<Diagnostic> diags;
  if (!ReadFileBounded(path, kMax, text, diags)) {
    s.err << Render(diags, "");
    return false;
  }
  return true;
}

int Main(CLI::App& app, Runner& runner, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // CLI11 prints the message
    return code == 0 ? 0 : 2;
  }
  Streams streams{std::cout, std::cerr};
  try {
    return runner ? runner(streams) : 0;
  } catch (const std::exception& e) {
    std::cerr << "rtlplan: error: " << e.what() << "\n";
    return 2;
  }
}

CLI::Validator FiniteIn(double lo, double hi) {
  std::ostringstream name;
  name << "FINITE in [" << lo << ", " << hi << "]";
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        double v = 0;
        std::istringstream in(text);
        in >> v;
        if (in.fail() || !in.eof() || !std::isfinite(v) || v < lo || v > hi) {
          std::ostringstream m;
          m << "must be a finite number in [" << lo << ", " << hi << "], got " << text;
          return m.str();
        }
        return std::string();
      },
      name.str());
}

bool ReadFormulaInputs(const std::vector<std::string>& formulas,
                       const std::vector<std::string>& files, Streams& s,
                       std::vector<logic::Formula>& out, std::vector<std::string>* texts,
                       std::vector<std::string>* places) {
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
    if (places) places->push_back(name);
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
      if (places)
        places->push_back((file == "-" ? "<stdin>" : file) + ":" + std::to_string(r.lines[i]));
    }
  }
  return ok;
}

}  // namespace rtlplan::cli
