#include "inputs.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>
#include <streambuf>
#include <vector>

#include "rtlplan/core/file.h"
#include "rtlplan/core/suggest.h"
#include "rtlplan/logic/parser.h"

namespace rtlplan::cli {

namespace {

// Standard output as the verbs write it: buffered, written with write(2), and the first
// failure kept with its errno (a full disk, a closed descriptor), so that the command
// can say why its output was lost and exit with an error.
class CheckedOutput : public std::streambuf {
 public:
  explicit CheckedOutput(int fd) : fd_(fd) {
    setp(buffer_.data(), buffer_.data() + buffer_.size());
  }
  ~CheckedOutput() override { Drain(); }
  CheckedOutput(const CheckedOutput&) = delete;
  CheckedOutput& operator=(const CheckedOutput&) = delete;
  int error() const noexcept { return error_; }

 protected:
  int_type overflow(int_type c) override {
    if (!Drain()) return traits_type::eof();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  int sync() override { return Drain() ? 0 : -1; }

 private:
  // Writes what is buffered; after a failure, output is dropped (the error is kept).
  bool Drain() {
    const char* p = pbase();
    std::size_t left = static_cast<std::size_t>(pptr() - pbase());
    while (left > 0 && error_ == 0) {
      const ssize_t n = ::write(fd_, p, left);
      if (n < 0) {
        if (errno == EINTR) continue;
        error_ = errno;
        break;
      }
      p += n;
      left -= static_cast<std::size_t>(n);
    }
    setp(buffer_.data(), buffer_.data() + buffer_.size());
    return error_ == 0;
  }

  int fd_;
  int error_ = 0;
  std::vector<char> buffer_ = std::vector<char>(std::size_t{1} << 16);  // (not on the stack)
};

// A standard stream that was closed (`>&-`, `<&-`) gets /dev/null opened the wrong way
// round on its descriptor: reading or writing it then fails, and says so, and no file this
// process opens later takes that number (a log opened as descriptor 1 would receive the
// output).
void HoldClosedStandardStreams() {
  for (const int fd : {0, 1, 2}) {
    if (::fcntl(fd, F_GETFD) != -1 || errno != EBADF) continue;
    const int held = ::open("/dev/null", (fd == 0 ? O_WRONLY : O_RDONLY) | O_CLOEXEC);
    if (held >= 0 && held != fd) {
      ::dup2(held, fd);
      ::close(held);
    }
  }
}

}  // namespace

bool ReadFileText(const std::string& path, Streams& s, std::string& text) {
  constexpr std::size_t kMax = std::size_t{64} << 20;
  if (path == "-") {
    std::string error;
    if (!ReadDescriptorBounded(0, kMax, text, error)) {
      s.err << "<stdin>: error: cannot read standard input: " << error << "\n";
      return false;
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

namespace {

// The command as typed so far: "rtlplan run".
std::string CommandName(const CLI::App* sub) {
  std::string name;
  for (const CLI::App* a = sub; a != nullptr; a = a->get_parent())
    name = (a->get_parent() == nullptr ? std::string("rtlplan") : a->get_name()) +
           (name.empty() ? "" : " " + name);
  return name;
}

// A mistake CLI11 words badly, said with what was probably meant: an unknown verb, an
// unknown option. True when it printed the message.
bool ExplainMistake(CLI::App& app, const CLI::ParseError& e, int argc, char** argv) {
  // The deepest verb the command line selected.
  CLI::App* sub = &app;
  while (!sub->get_subcommands().empty()) sub = sub->get_subcommands().back();
  if (sub == &app && argc > 1 && argv[1][0] != '-') {
    std::vector<std::string> verbs;
    for (const CLI::App* v : app.get_subcommands([](CLI::App*) { return true; }))
      verbs.push_back(v->get_name());
    if (std::find(verbs.begin(), verbs.end(), argv[1]) == verbs.end()) {
      std::cerr << "rtlplan: error: unknown command '" << argv[1] << "'"
                << DidYouMean(argv[1], verbs) << " (rtlplan --help lists the commands)\n";
      return true;
    }
  }
  if (dynamic_cast<const CLI::ExtrasError*>(&e) == nullptr) return false;
  std::vector<std::string> flags;
  for (const CLI::App* a = sub; a != nullptr; a = a->get_parent()) {
    for (const CLI::Option* o : a->get_options()) {
      for (const std::string& l : o->get_lnames()) flags.push_back("--" + l);
      for (const std::string& n : o->get_snames()) flags.push_back("-" + n);
    }
  }
  for (const std::string& extra : sub->remaining()) {
    if (extra.size() < 2 || extra[0] != '-') continue;
    const std::string flag = extra.substr(0, extra.find('='));
    std::cerr << CommandName(sub) << ": error: unknown option '" << flag << "'"
              << DidYouMean(flag, flags) << " (" << CommandName(sub)
              << " --help lists the options)\n";
    return true;
  }
  std::string args;
  for (const std::string& extra : sub->remaining()) args += " " + extra;
  std::cerr << CommandName(sub) << ": error: unexpected argument" << args << " ("
            << CommandName(sub) << " --help says what it takes)\n";
  return true;
}

}  // namespace

int Main(CLI::App& app, Runner& runner, int argc, char** argv) {
  HoldClosedStandardStreams();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() != 0 && ExplainMistake(app, e, argc, argv)) return 2;
    const int code = app.exit(e);  // CLI11 prints the message (--help: to standard output)
    std::string error;
    if (!FlushChecked(std::cout, error)) {
      std::cerr << "rtlplan: error: cannot write the output: " << error << "\n";
      return 2;
    }
    return code == 0 ? 0 : 2;
  }
  CheckedOutput out_buffer(1);
  std::ostream out(&out_buffer);
  Streams streams{out, std::cerr};
  int status = 2;
  try {
    status = runner ? runner(streams) : 0;
  } catch (const std::exception& e) {
    std::cerr << "rtlplan: error: " << e.what() << "\n";
    status = 2;
  }
  // Output that did not get out is an error, whatever the verb found.
  out.flush();
  if (out_buffer.error() != 0) {
    std::cerr << "rtlplan: error: cannot write the output: " << std::strerror(out_buffer.error())
              << "\n";
    if (status == 0) status = 2;
  }
  return status;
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

CLI::Validator WholeIn(std::int64_t lo, std::int64_t hi) {
  std::ostringstream name;
  name << "INT in [" << lo << ", " << hi << "]";
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        std::int64_t v = 0;
        const char* begin = text.data();
        const char* end = text.data() + text.size();
        if (begin != end && *begin == '+') ++begin;
        const auto [stop, ec] = std::from_chars(begin, end, v);
        if (ec != std::errc() || stop != end || begin == end || v < lo || v > hi) {
          std::ostringstream m;
          m << "must be a whole number in [" << lo << ", " << hi << "], got " << text;
          return m.str();
        }
        return std::string();
      },
      name.str());
}

CLI::Validator Seed() { return WholeIn(0, std::numeric_limits<std::int64_t>::max()); }

void AddMaxWork(CLI::App* command, std::uint64_t& max_work, const std::string& what) {
  command
      ->add_option("--max-work", max_work,
                   "steps of work " + what +
                       " may take (a bound on its time that does not "
                       "depend on the machine: about 10^7 steps a second)")
      ->capture_default_str()
      ->check(WholeIn(1, 1000000000000));
}

CLI::Validator OutputPath() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        if (text.empty()) return "an empty path";
        if (text.find('\0') != std::string::npos) return "a path with a NUL byte";
        return std::string();
      },
      "PATH");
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
