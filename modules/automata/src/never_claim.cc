// Reader for spin's never claims (the cross-check oracle of the translator).
#include <cctype>
#include <map>

#include "bdd_automaton.h"
#include "rtlplan/automata/io.h"

namespace rtlplan::automata {
namespace {

class NeverParser {
 public:
  NeverParser(std::string_view text, std::string_view source) : text_(text), source_(source) {
    m_.set_node_limit(std::size_t{1} << 20);
  }

  Result<Automaton> Run() {
    // Split into lines; comments /* */ removed.
    std::string clean;
    for (std::size_t i = 0; i < text_.size(); ++i) {
      if (text_.substr(i, 2) == "/*") {
        const std::size_t end = text_.find("*/", i + 2);
        if (end == std::string_view::npos) {
          return Fail(static_cast<std::size_t>(LocationOf(text_, i).line - 1),
                      "unterminated comment");
        }
        for (std::size_t k = i; k < end + 2; ++k) clean += text_[k] == '\n' ? '\n' : ' ';
        i = end + 1;
        continue;
      }
      clean += text_[i];
    }
    std::vector<std::string> lines;
    std::size_t start = 0;
    while (start <= clean.size()) {
      std::size_t nl = clean.find('\n', start);
      if (nl == std::string::npos) nl = clean.size();
      lines.push_back(clean.substr(start, nl - start));
      start = nl + 1;
    }
    bool in_claim = false;
    std::int64_t current = -1;
    bool pending_label = false;  // labels stacked without a body yet
    for (std::size_t ln = 0; ln < lines.size(); ++ln) {
      std::string line = Trim(lines[ln]);
      if (line.empty()) continue;
      if (!in_claim) {
        if (line.rfind("never", 0) == 0) {
          in_claim = true;
          continue;
        }
        return Fail(ln, "expected 'never {'");
      }
      if (line == "}") break;
      if (line == "do" || line == "if") {
        in_do_ = line == "do";
        continue;
      }
      if (line == "od;" || line == "fi;" || line == "od" || line == "fi") continue;
      // A label: "name:"
      if (line.back() == ':' && line.find(' ') == std::string::npos) {
        const std::string name = line.substr(0, line.size() - 1);
        if (!pending_label) {
          current = static_cast<std::int64_t>(states_.size());
          states_.push_back({});
          pending_label = true;
        }
        label_of_[name] = static_cast<std::uint32_t>(current);
        if (name.rfind("accept", 0) == 0) states_[current].accepting = true;
        if (states_.size() == 1) initial_ = 0;
        continue;
      }
      if (current < 0) return Fail(ln, "statement before any state label");
      pending_label = false;
      if (line == "skip" || line == "skip;") {
        states_[current].skip = true;
        continue;
      }
      if (line == "false;" || line == "false") continue;
      if (line.rfind("::", 0) == 0) {
        std::string rest = Trim(line.substr(2));
        bool atomic = false;
        if (rest.rfind("atomic", 0) == 0) {
          atomic = true;
          const std::size_t brace = rest.find('{');
          if (brace == std::string::npos) return Fail(ln, "expected '{' after 'atomic'");
          rest = Trim(rest.substr(brace + 1));
        }
        const std::size_t arrow = rest.find("->");
        if (arrow == std::string::npos) {
          // A bare guard: no transition if false; in a `do` loop, a self-loop.
          std::string guard = rest;
          if (!guard.empty() && guard.back() == ';') guard.pop_back();
          std::optional<Bdd> label = ParseCondition(Trim(guard), ln);
          if (!label) return Result<Automaton>::Failure(std::move(diags_));
          if (*label == kBddFalse) continue;
          if (!in_do_) return Fail(ln, "a guard without 'goto' outside a 'do' loop");
          Option o;
          o.label = *label;
          o.self = true;
          o.line = ln;
          states_[current].options.push_back(o);
          continue;
        }
        const std::string cond = Trim(rest.substr(0, arrow));
        const std::string action = Trim(rest.substr(arrow + 2));
        std::optional<Bdd> label = ParseCondition(cond, ln);
        if (!label) return Result<Automaton>::Failure(std::move(diags_));
        Option o;
        o.label = *label;
        if (atomic || action.rfind("assert", 0) == 0) {
          o.to_accept_all = true;
        } else if (action.rfind("goto", 0) == 0) {
          o.target = Trim(action.substr(4));
        } else {
          return Fail(ln, "expected 'goto' or 'assert' after '->'");
        }
        o.line = ln;
        states_[current].options.push_back(o);
        continue;
      }
      return Fail(ln, "unexpected statement '" + line + "'");
    }
    return Build();
  }

 private:
  struct Option {
    Bdd label = kBddTrue;
    std::string target;
    bool to_accept_all = false;
    bool self = false;
    std::size_t line = 0;
  };
  struct State {
    bool accepting = false;
    bool skip = false;
    std::vector<Option> options;
  };

  static std::string Trim(const std::string& s) {
    std::size_t b = 0, e = s.size();
    while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
    while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
    return s.substr(b, e - b);
  }

  void Error(std::size_t line, std::string message) {
    Diagnostic d;
    d.source = std::string(source_);
    d.location = {static_cast<int>(line) + 1, 1};
    d.message = std::move(message);
    diags_.push_back(std::move(d));
  }
  Result<Automaton> Fail(std::size_t line, std::string message) {
    Error(line, std::move(message));
    return Result<Automaton>::Failure(std::move(diags_));
  }

  int ApIndex(const std::string& name) {
    for (std::size_t i = 0; i < aps_.size(); ++i) {
      if (aps_[i] == name) return static_cast<int>(i);
    }
    aps_.push_back(name);
    return static_cast<int>(aps_.size() - 1);
  }

  // C-like Boolean expression: || < && < !, parentheses, 1 0 true false, names.
  std::optional<Bdd> ParseCondition(const std::string& text, std::size_t line) {
    cond_ = text;
    at_ = 0;
    line_ = line;
    std::optional<Bdd> r = Or();
    Skip();
    if (r && at_ != cond_.size()) {
      Error(line, "unexpected text in condition: '" + cond_.substr(at_) + "'");
      return std::nullopt;
    }
    return r;
  }
  void Skip() {
    while (at_ < cond_.size() && std::isspace(static_cast<unsigned char>(cond_[at_]))) ++at_;
  }
  bool Eat(const char* s) {
    Skip();
    const std::string_view sv(s);
    if (cond_.compare(at_, sv.size(), sv) == 0) {
      at_ += sv.size();
      return true;
    }
    return false;
  }
  std::optional<Bdd> Or() {
    std::optional<Bdd> l = And();
    while (l && Eat("||")) {
      std::optional<Bdd> r = And();
      if (!r) return std::nullopt;
      l = m_.Or(*l, *r);
    }
    return l;
  }
  std::optional<Bdd> And() {
    std::optional<Bdd> l = Atom();
    while (l && Eat("&&")) {
      std::optional<Bdd> r = Atom();
      if (!r) return std::nullopt;
      l = m_.And(*l, *r);
    }
    return l;
  }
  std::optional<Bdd> Atom() {
    if (++depth_ > 500) {
      Error(line_, "condition nested too deeply");
      return std::nullopt;
    }
    std::optional<Bdd> r;
    Skip();
    if (Eat("!")) {
      std::optional<Bdd> a = Atom();
      if (a) r = m_.Not(*a);
    } else if (Eat("(")) {
      r = Or();
      if (r && !Eat(")")) {
        Error(line_, "expected ')' in condition");
        r.reset();
      }
    } else {
      std::size_t b = at_;
      while (at_ < cond_.size() &&
             (std::isalnum(static_cast<unsigned char>(cond_[at_])) || cond_[at_] == '_')) {
        ++at_;
      }
      const std::string word = cond_.substr(b, at_ - b);
      if (word == "1" || word == "true") {
        r = kBddTrue;
      } else if (word == "0" || word == "false") {
        r = kBddFalse;
      } else if (!word.empty() && !std::isdigit(static_cast<unsigned char>(word[0]))) {
        const int v = ApIndex(word);
        if (v >= 64) {
          Error(line_, "more than 64 propositions");
        } else {
          r = m_.Var(v);
        }
      } else {
        Error(line_, "expected a condition, found '" + cond_.substr(b) + "'");
      }
    }
    --depth_;
    return r;
  }

  Result<Automaton> Build() {
    detail::BddAutomaton b;
    b.m = &m_;
    b.state_based = true;
    b.num_acc = 1;
    const std::uint32_t n = static_cast<std::uint32_t>(states_.size());
    b.out.resize(n + 1);  // the last state: accepting, all letters
    b.accepting.assign(n + 1, false);
    const std::uint32_t sink = n;
    b.accepting[sink] = true;
    b.out[sink].push_back({sink, kBddTrue, 0});
    for (std::uint32_t q = 0; q < n; ++q) {
      const State& s = states_[q];
      b.accepting[q] = s.accepting;
      if (s.skip) {
        // `skip` ends the claim: every continuation is accepted.
        b.accepting[q] = true;
        b.out[q].push_back({q, kBddTrue, 0});
      }
      for (const Option& o : s.options) {
        if (o.to_accept_all || o.self) {
          b.out[q].push_back({o.self ? q : sink, o.label, 0});
          continue;
        }
        auto it = label_of_.find(o.target);
        if (it == label_of_.end()) return Fail(o.line, "unknown label '" + o.target + "'");
        b.out[q].push_back({it->second, o.label, 0});
      }
    }
    b.aps = aps_;
    b.initial = states_.empty() ? sink : initial_;
    detail::MergeParallelEdges(b);
    return Result<Automaton>(detail::ToAutomaton(b));
  }

  std::string_view text_, source_;
  std::vector<Diagnostic> diags_;
  BddManager m_;
  std::vector<std::string> aps_;
  std::vector<State> states_;
  std::map<std::string, std::uint32_t> label_of_;
  std::uint32_t initial_ = 0;
  std::string cond_;
  std::size_t at_ = 0, line_ = 0;
  int depth_ = 0;
  bool in_do_ = true;
};

}  // namespace

Result<Automaton> ReadNeverClaim(std::string_view text, std::string_view source_name) {
  try {
    return NeverParser(text, source_name).Run();
  } catch (const std::exception& e) {  // a condition too complex for the BDD budget, or memory
    Diagnostic d;
    d.source = std::string(source_name);
    d.message = std::string("cannot read the never claim: ") + e.what();
    return Result<Automaton>::Failure({d});
  }
}

}  // namespace rtlplan::automata
