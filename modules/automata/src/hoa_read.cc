// HOA v1 reader: lexer, header, body; labels to BDDs, then to cubes.
#include <algorithm>
#include <cctype>
#include <map>
#include <optional>

#include "bdd_automaton.h"
#include "rtlplan/automata/io.h"
#include "rtlplan/core/budget.h"
#include "rtlplan/core/stack.h"

namespace rtlplan::automata {
namespace {

// A state number as read: the lexer keeps numbers of more than 9 digits as -1.
std::string StateNumber(long long v) {
  return v < 0 ? std::string("(a number of more than 9 digits)") : std::to_string(v);
}

enum class T {
  kEnd,
  kHeader,
  kIdent,
  kInt,
  kString,
  kAlias,
  kPunct,
  kBody,
  kEndMark,
  kAbort,
  kBad
};

struct Token {
  T kind = T::kEnd;
  std::string text;
  std::size_t offset = 0;
  long long value = 0;
};

class HoaParser {
 public:
  HoaParser(std::string_view text, const HoaReadOptions& o) : text_(text), o_(o) {
    m_.set_node_limit(std::size_t{1} << 20);  // labels of outside text: about 12 MB of BDD
  }

  Result<Automaton> Run() {
    Lex();
    if (!ParseHeader() || !ParseBody()) return Result<Automaton>::Failure(std::move(diags_));
    Result<Automaton> built = Build();
    if (!built.ok() || !trailing_automaton_) return built;
    Diagnostic d;
    d.source = o_.source_name;
    d.location = LocationOf(text_, *trailing_automaton_);
    d.length = 4;
    d.severity = Severity::kWarning;
    d.message = "another automaton follows '--END--': only the first is read";
    return Result<Automaton>(std::move(built).value(), {d});
  }

 private:
  // --- Diagnostics and lexer ----------------------------------------------------------------
  void Error(std::size_t offset, std::string message, std::size_t length = 1) {
    Diagnostic d;
    d.source = o_.source_name;
    d.location = LocationOf(text_, offset);
    d.length = static_cast<int>(length);
    d.message = std::move(message);
    diags_.push_back(std::move(d));
  }

  void Lex() {
    std::size_t i = 0;
    const std::size_t n = text_.size();
    while (i < n) {
      const char c = text_[i];
      if (std::isspace(static_cast<unsigned char>(c))) {
        ++i;
        continue;
      }
      if (c == '/' && i + 1 < n && text_[i + 1] == '*') {
        const std::size_t end = text_.find("*/", i + 2);
        if (end == std::string_view::npos) {
          Error(i, "unterminated comment", 2);
          break;
        }
        i = end + 2;
        continue;
      }
      const std::size_t start = i;
      if (text_.substr(i, 8) == "--BODY--") {
        tokens_.push_back({T::kBody, "--BODY--", start});
        i += 8;
      } else if (text_.substr(i, 7) == "--END--") {
        tokens_.push_back({T::kEndMark, "--END--", start});
        i += 7;
      } else if (text_.substr(i, 9) == "--ABORT--") {
        tokens_.push_back({T::kAbort, "--ABORT--", start});
        i += 9;
      } else if (c == '"') {
        std::string s;
        ++i;
        while (i < n && text_[i] != '"') {
          if (text_[i] == '\\' && i + 1 < n) ++i;
          s += text_[i++];
        }
        if (i >= n)
          Error(start, "unterminated string");
        else
          ++i;
        tokens_.push_back({T::kString, s, start});
      } else if (std::isdigit(static_cast<unsigned char>(c))) {
        while (i < n && std::isdigit(static_cast<unsigned char>(text_[i]))) ++i;
        Token t{T::kInt, std::string(text_.substr(start, i - start)), start};
        t.value = t.text.size() > 9 ? -1 : std::stoll(t.text);
        tokens_.push_back(t);
      } else if (c == '@' || std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
        ++i;
        while (i < n && (std::isalnum(static_cast<unsigned char>(text_[i])) || text_[i] == '_' ||
                         text_[i] == '-')) {
          ++i;
        }
        std::string word(text_.substr(start, i - start));
        if (c == '@') {
          tokens_.push_back({T::kAlias, word, start});
        } else if (i < n && text_[i] == ':') {
          ++i;
          tokens_.push_back({T::kHeader, word + ":", start});
        } else {
          tokens_.push_back({T::kIdent, word, start});
        }
      } else if (std::string_view("[]{}()!&|").find(c) != std::string_view::npos) {
        tokens_.push_back({T::kPunct, std::string(1, c), start});
        ++i;
      } else {
        Error(start, std::string("unexpected character '") + c + "'");
        ++i;
      }
    }
    tokens_.push_back({T::kEnd, "", n});
  }

  // The place for "expected X": the next token, or just after the previous one when the
  // next is on a later line (the mistake is the end of that line); and what was found.
  std::pair<std::size_t, std::string> Found() const {
    if (pos_ == 0) return {Peek().offset, Describe(Peek())};
    const std::size_t after =
        tokens_[pos_ - 1].offset + std::max<std::size_t>(1, tokens_[pos_ - 1].text.size());
    const std::size_t next = std::max(after, Peek().offset);
    if (text_.substr(after, next - after).find('\n') == std::string_view::npos)
      return {Peek().offset, Describe(Peek())};
    return {after, "the end of the line"};
  }

  const Token& Peek() const { return tokens_[pos_]; }
  const Token& Next() {
    const Token& t = tokens_[pos_];
    if (t.kind != T::kEnd) ++pos_;
    return t;
  }
  bool IsPunct(const char* p) const { return Peek().kind == T::kPunct && Peek().text == p; }
  bool Expect(const char* p) {
    if (IsPunct(p)) {
      Next();
      return true;
    }
    Error(Peek().offset, std::string("expected '") + p + "', found " + Describe(Peek()));
    return false;
  }
  static std::string Describe(const Token& t) {
    return t.kind == T::kEnd ? std::string("the end of the file") : "'" + t.text + "'";
  }

  // --- Header --------------------------------------------------------------------------------
  bool ParseHeader() {
    if (Peek().kind != T::kHeader || Peek().text != "HOA:") {
      Error(Peek().offset, "expected 'HOA: v1' at the start of the automaton");
      return false;
    }
    Next();
    if (Peek().kind != T::kIdent || Peek().text != "v1") {
      Error(Peek().offset, "only HOA version v1 is supported, found " + Describe(Peek()));
      return false;
    }
    Next();
    while (Peek().kind == T::kHeader) {
      const Token h = Next();
      if (h.text == "States:") {
        if (Peek().kind != T::kInt || Peek().value < 0) {
          Error(Peek().offset, "expected the number of states after 'States:'");
          return false;
        }
        num_states_ = Next().value;
        if (num_states_ > kMaxStates) {
          Error(tokens_[pos_ - 1].offset,
                "at most " + std::to_string(kMaxStates) + " states are supported");
          return false;
        }
      } else if (h.text == "Start:") {
        if (Peek().kind != T::kInt) {
          Error(Peek().offset, "expected a state number after 'Start:'");
          return false;
        }
        starts_.push_back({Next().value, h.offset});
        if (IsPunct("&")) {
          Error(Peek().offset,
                "alternating automata (conjunctions of start states) are not supported");
          return false;
        }
      } else if (h.text == "AP:") {
        if (Peek().kind != T::kInt) {
          Error(Peek().offset, "expected the number of propositions after 'AP:'");
          return false;
        }
        const Token count = Next();
        while (Peek().kind == T::kString) {
          const Token ap = Next();
          if (std::any_of(ap.text.begin(), ap.text.end(),
                          [](char ch) { return static_cast<unsigned char>(ch) < 0x20; })) {
            Error(ap.offset, "a proposition's name has a control character (a NUL, a newline)",
                  ap.text.size() + 2);
            return false;
          }
          if (std::find(aps_.begin(), aps_.end(), ap.text) != aps_.end()) {
            Error(ap.offset, "proposition \"" + ap.text + "\" is listed twice in 'AP:'",
                  ap.text.size() + 2);
            return false;
          }
          aps_.push_back(ap.text);
        }
        if (static_cast<long long>(aps_.size()) != count.value) {
          Error(count.offset, "'AP:' announces " + count.text + " propositions but lists " +
                                  std::to_string(aps_.size()));
          return false;
        }
        if (aps_.size() > 64) {
          Error(count.offset, "at most 64 propositions are supported");
          return false;
        }
      } else if (h.text == "Alias:") {
        if (Peek().kind != T::kAlias) {
          Error(Peek().offset, "expected an @alias name after 'Alias:'");
          return false;
        }
        const Token alias = Next();
        const std::string name = alias.text;
        if (const auto it = alias_places_.find(name); it != alias_places_.end()) {
          Error(alias.offset,
                "alias " + name + " is defined twice (first on line " +
                    std::to_string(LocationOf(text_, it->second).line) + ")",
                name.size());
          return false;
        }
        alias_places_[name] = alias.offset;
        std::optional<Bdd> b = ParseLabelExpr();
        if (!b) return false;
        aliases_[name] = *b;
      } else if (h.text == "Acceptance:") {
        if (!ParseAcceptance()) return false;
      } else if (h.text == "properties:") {
        while (Peek().kind == T::kIdent) {
          if (Peek().text == "implicit-labels") implicit_labels_ = true;
          Next();
        }
      } else {
        // acc-name:, name:, tool:, and any other header item: skip its values.
        while (Peek().kind == T::kIdent || Peek().kind == T::kInt || Peek().kind == T::kString) {
          Next();
        }
      }
    }
    if (Peek().kind != T::kBody) {
      Error(Peek().offset, "expected a header item or '--BODY--', found " + Describe(Peek()));
      return false;
    }
    Next();
    if (!have_acceptance_) {
      Error(0, "missing 'Acceptance:' header line");
      return false;
    }
    return true;
  }

  // Acceptance: a conjunction of Inf(i) (generalized Büchi), `t` or `f`.
  bool ParseAcceptance() {
    if (Peek().kind != T::kInt) {
      Error(Peek().offset, "expected the number of acceptance sets after 'Acceptance:'");
      return false;
    }
    const Token count = Next();
    num_sets_ = static_cast<int>(count.value);
    if (num_sets_ > 32 || num_sets_ < 0) {
      Error(count.offset, "at most 32 acceptance sets are supported");
      return false;
    }
    have_acceptance_ = true;
    const std::size_t start = Peek().offset;
    if (Peek().kind == T::kIdent && (Peek().text == "t" || Peek().text == "f")) {
      reject_all_ = Next().text == "f";
      required_ = 0;
      return true;
    }
    if (!ParseAccConjunction(start, count.text, 0)) return false;
    if (IsPunct(")")) {
      Error(Peek().offset, "unmatched ')' in the acceptance condition");
      return false;
    }
    return true;
  }

  // acc ::= atom ('&' atom)*;  atom ::= 'Inf' '(' set ')' | '(' acc ')'. Parentheses are
  // matched: `(Inf(0)` and `Inf(0))` are mistakes.
  bool ParseAccConjunction(std::size_t start, const std::string& count, int depth) {
    while (true) {
      if (IsPunct("(")) {
        const Token open = Next();
        if (depth >= kMaxAccDepth) {
          Error(open.offset, "acceptance condition nested too deeply");
          return false;
        }
        if (!ParseAccConjunction(start, count, depth + 1)) return false;
        if (!IsPunct(")")) {
          const auto [at, found] = Found();
          Error(at, "expected ')' to close the '(' at column " +
                        std::to_string(LocationOf(text_, open.offset).column) +
                        " of the acceptance condition, found " + found);
          return false;
        }
        Next();
      } else if (Peek().kind == T::kIdent && Peek().text == "Inf") {
        Next();
        if (!Expect("(")) return false;
        if (IsPunct("!") || Peek().kind != T::kInt || Peek().value < 0 ||
            Peek().value >= num_sets_) {
          Error(Peek().offset, "expected an acceptance set number below " + count);
          return false;
        }
        required_ |= AccMarks{1} << Next().value;
        if (!Expect(")")) return false;
      } else {
        Error(start,
              "unsupported acceptance condition: only Büchi and generalized Büchi "
              "(Inf(0)&Inf(1)&...) are read");
        return false;
      }
      if (IsPunct("&")) {
        Next();
        continue;
      }
      if (IsPunct("|")) {
        Error(start,
              "unsupported acceptance condition: disjunctions (Rabin, Streett, parity) are "
              "not read; use Büchi or generalized Büchi");
        return false;
      }
      return true;
    }
  }

  // label-expr with | < & < !, over AP indices, t, f and @aliases.
  std::optional<Bdd> ParseLabelExpr() {
    std::optional<Bdd> l = ParseLabelAnd();
    while (l && IsPunct("|")) {
      Next();
      std::optional<Bdd> r = ParseLabelAnd();
      if (!r) return std::nullopt;
      l = m_.Or(*l, *r);
    }
    return l;
  }
  std::optional<Bdd> ParseLabelAnd() {
    std::optional<Bdd> l = ParseLabelAtom();
    while (l && IsPunct("&")) {
      Next();
      std::optional<Bdd> r = ParseLabelAtom();
      if (!r) return std::nullopt;
      l = m_.And(*l, *r);
    }
    return l;
  }
  std::optional<Bdd> ParseLabelAtom() {
    if (++depth_ > max_label_depth_) {
      Error(Peek().offset,
            "label nested too deeply (more than " + std::to_string(max_label_depth_) + " levels)");
      --depth_;
      return std::nullopt;
    }
    std::optional<Bdd> r;
    const Token& t = Peek();
    if (IsPunct("!")) {
      Next();
      std::optional<Bdd> a = ParseLabelAtom();
      if (a) r = m_.Not(*a);
    } else if (IsPunct("(")) {
      Next();
      r = ParseLabelExpr();
      if (r && !Expect(")")) r.reset();
    } else if (t.kind == T::kIdent && (t.text == "t" || t.text == "f")) {
      r = t.text == "t" ? kBddTrue : kBddFalse;
      Next();
    } else if (t.kind == T::kInt) {
      if (t.value < 0 || t.value >= static_cast<long long>(aps_.size())) {
        Error(t.offset,
              "proposition " + t.text + " is not declared (AP: has " + std::to_string(aps_.size()) +
                  ")",
              t.text.size());
      } else {
        r = m_.Var(static_cast<int>(t.value));
      }
      Next();
    } else if (t.kind == T::kAlias) {
      auto it = aliases_.find(t.text);
      if (it == aliases_.end()) {
        Error(t.offset, "unknown alias " + t.text, t.text.size());
      } else {
        r = it->second;
      }
      Next();
    } else {
      Error(t.offset, "expected a label expression, found " + Describe(t));
    }
    --depth_;
    return r;
  }

  std::optional<AccMarks> ParseAccSig() {
    AccMarks marks = 0;
    Next();  // '{'
    while (Peek().kind == T::kInt) {
      const Token t = Next();
      if (t.value < 0 || t.value >= num_sets_) {
        Error(t.offset,
              "acceptance set " + t.text + " is out of range (" + std::to_string(num_sets_) +
                  " sets)",
              t.text.size());
        return std::nullopt;
      }
      marks |= AccMarks{1} << t.value;
    }
    if (!Expect("}")) return std::nullopt;
    return marks;
  }

  // --- Body ----------------------------------------------------------------------------------
  struct RawEdge {
    long long dst;
    std::optional<Bdd> label;
    AccMarks acc;
    std::size_t offset;
  };
  struct RawState {
    bool defined = false;
    std::optional<Bdd> label;
    AccMarks acc = 0;
    std::string name;
    std::vector<RawEdge> edges;
  };

  bool ParseBody() {
    while (Peek().kind == T::kHeader && Peek().text == "State:") {
      const Token st = Next();
      std::optional<Bdd> state_label;
      if (IsPunct("[")) {
        Next();
        state_label = ParseLabelExpr();
        if (!state_label || !Expect("]")) return false;
      }
      if (Peek().kind != T::kInt || Peek().value < 0) {
        Error(Peek().offset, "expected a state number after 'State:'");
        return false;
      }
      const Token id = Next();
      if (num_states_ >= 0 && id.value >= num_states_) {
        Error(
            id.offset,
            "state " + id.text + " is out of range ('States: " + std::to_string(num_states_) + "')",
            id.text.size());
        return false;
      }
      if (id.value >= kMaxStates) {
        Error(id.offset, "state number too large", id.text.size());
        return false;
      }
      if (states_.size() <= static_cast<std::size_t>(id.value)) states_.resize(id.value + 1);
      RawState& s = states_[id.value];
      if (s.defined) {
        Error(st.offset, "state " + id.text + " is defined twice", 6);
        return false;
      }
      s.defined = true;
      s.label = state_label;
      if (Peek().kind == T::kString) s.name = Next().text;
      if (IsPunct("{")) {
        std::optional<AccMarks> m = ParseAccSig();
        if (!m) return false;
        s.acc = *m;
      }
      // Edges until the next state or the end.
      while (IsPunct("[") || Peek().kind == T::kInt) {
        RawEdge e{0, std::nullopt, 0, Peek().offset};
        if (IsPunct("[")) {
          Next();
          e.label = ParseLabelExpr();
          if (!e.label || !Expect("]")) return false;
        }
        if (Peek().kind != T::kInt) {
          const auto [at, found] = Found();
          Error(at, "expected a destination state, found " + found);
          return false;
        }
        e.dst = Next().value;
        if (IsPunct("&")) {
          Error(Peek().offset, "alternating automata (conjunctions of states) are not supported");
          return false;
        }
        if (IsPunct("{")) {
          std::optional<AccMarks> m = ParseAccSig();
          if (!m) return false;
          e.acc = *m;
        }
        states_[id.value].edges.push_back(e);
      }
    }
    if (Peek().kind == T::kAbort) {
      Error(Peek().offset, "the automaton was aborted (--ABORT--)", 9);
      return false;
    }
    if (Peek().kind != T::kEndMark) {
      Error(Peek().offset, "expected 'State:' or '--END--', found " + Describe(Peek()));
      return false;
    }
    Next();
    // After --END--: another automaton (read alone, with a warning), or a mistake.
    if (Peek().kind == T::kHeader && Peek().text == "HOA:") {
      trailing_automaton_ = Peek().offset;
    } else if (Peek().kind != T::kEnd) {
      Error(Peek().offset, "unexpected " + Describe(Peek()) + " after '--END--'");
    }
    return diags_.empty();
  }

  Result<Automaton> Build() {
    // Tables cover the states that are defined or referenced, not merely declared.
    std::size_t n = states_.size();
    for (const RawState& s : states_) {
      for (const RawEdge& e : s.edges) {
        if (e.dst >= 0 && e.dst < (num_states_ >= 0 ? num_states_ : kMaxStates)) {
          n = std::max(n, static_cast<std::size_t>(e.dst) + 1);
        }
      }
    }
    for (const auto& [st, offset] : starts_) {
      if (st >= 0 && st < (num_states_ >= 0 ? num_states_ : kMaxStates)) {
        n = std::max(n, static_cast<std::size_t>(st) + 1);
      }
    }
    states_.resize(n);
    detail::BddAutomaton b;
    b.m = &m_;
    b.aps = aps_;
    b.num_acc = num_sets_;
    b.state_based = false;
    b.out.resize(states_.size());
    bool state_acc_only = true;
    for (std::size_t q = 0; q < states_.size(); ++q) {
      const RawState& s = states_[q];
      // Implicit labels (the k-th edge takes the k-th valuation): a state without a label
      // whose edges have none, with 2^|AP| of them. The 'implicit-labels' property is only
      // a hint (the format's own examples omit it); when it is given, the count must match.
      const bool unlabelled =
          !s.label && !s.edges.empty() &&
          std::none_of(s.edges.begin(), s.edges.end(), [](const RawEdge& e) { return e.label; });
      // (2^|AP| edges: more than any file holds from 40 propositions on.)
      const bool valuation_count =
          aps_.size() < 40 && s.edges.size() == (std::size_t{1} << aps_.size());
      if (implicit_labels_ && unlabelled && !valuation_count) {
        Error(s.edges[0].offset, "with implicit labels a state has 2^" +
                                     std::to_string(aps_.size()) + " edges, this one has " +
                                     std::to_string(s.edges.size()));
        continue;
      }
      const bool implicit = unlabelled && (implicit_labels_ || valuation_count);
      if (implicit) {
        // The k-th edge takes the k-th valuation, proposition 0 the lowest bit: the edges to
        // one state (with the same marks) are one edge, labelled by their set of valuations.
        std::vector<std::pair<std::pair<long long, AccMarks>, std::vector<std::uint64_t>>> groups;
        std::map<std::pair<long long, AccMarks>, std::size_t> group_of;
        for (std::size_t k = 0; k < s.edges.size(); ++k) {
          const RawEdge& e = s.edges[k];
          if (e.dst < 0 || static_cast<std::size_t>(e.dst) >= states_.size() ||
              (num_states_ >= 0 && e.dst >= num_states_)) {
            Error(e.offset, "destination state " + StateNumber(e.dst) + " is out of range");
            continue;
          }
          const auto key = std::make_pair(e.dst, e.acc | s.acc);
          auto [it, fresh] = group_of.emplace(key, groups.size());
          if (fresh) groups.push_back({key, {}});
          groups[it->second].second.push_back(k);
          if (e.acc != 0) state_acc_only = false;
        }
        for (const auto& [key, valuations] : groups) {
          const Bdd label = m_.FromValuations(valuations, static_cast<int>(aps_.size()));
          b.out[q].push_back({static_cast<std::uint32_t>(key.first), label, key.second});
        }
        continue;
      }
      for (const RawEdge& e : s.edges) {
        if (e.dst < 0 || static_cast<std::size_t>(e.dst) >= states_.size() ||
            (num_states_ >= 0 && e.dst >= num_states_)) {
          Error(e.offset, "destination state " + StateNumber(e.dst) + " is out of range");
          continue;
        }
        Bdd label;
        if (e.label) {
          label = *e.label;
        } else if (s.label) {
          label = *s.label;
        } else {
          Error(e.offset,
                "edge without a label: label every edge of this state, or list one "
                "edge per valuation (2^" +
                    std::to_string(aps_.size()) + ", implicit labels)");
          continue;
        }
        if (e.acc != 0) state_acc_only = false;
        b.out[q].push_back({static_cast<std::uint32_t>(e.dst), label, e.acc | s.acc});
      }
    }
    if (!diags_.empty()) return Result<Automaton>::Failure(std::move(diags_));
    // Start states: none means no state (empty language); several get a fresh initial state.
    if (starts_.empty() || states_.empty()) {
      Automaton empty(aps_, o_.state_based, 1);
      empty.AddState();
      return Result<Automaton>(std::move(empty));
    }
    for (const auto& [s, offset] : starts_) {
      if (s < 0 || static_cast<std::size_t>(s) >= states_.size() ||
          (num_states_ >= 0 && s >= num_states_)) {
        Error(offset, "start state " + StateNumber(s) + " is out of range");
        return Result<Automaton>::Failure(std::move(diags_));
      }
    }
    if (starts_.size() == 1) {
      b.initial = static_cast<std::uint32_t>(starts_[0].first);
    } else {
      b.initial = b.num_states();
      b.out.emplace_back();
      for (const auto& [s, offset] : starts_) {
        for (const detail::BEdge& e : b.out[s]) b.out[b.initial].push_back(e);
      }
    }
    if (reject_all_) {
      Automaton empty(aps_, o_.state_based, 1);
      empty.AddState();
      return Result<Automaton>(std::move(empty));
    }
    // Sets that the condition does not require play no role.
    for (auto& edges : b.out) {
      for (detail::BEdge& e : edges) e.acc &= required_;
    }
    // Renumber the required sets densely (sets the condition ignores are dropped).
    std::vector<int> dense(32, -1);
    int k = 0;
    for (int i = 0; i < 32; ++i) {
      if ((required_ >> i) & 1) dense[i] = k++;
    }
    for (auto& edges : b.out) {
      for (detail::BEdge& e : edges) {
        AccMarks m = 0;
        for (int i = 0; i < 32; ++i) {
          if (((e.acc >> i) & 1) && dense[i] >= 0) m |= AccMarks{1} << dense[i];
        }
        e.acc = m;
      }
    }
    b.num_acc = k;
    if (!o_.state_based) return Result<Automaton>(detail::ToAutomaton(b));
    // Plain Büchi with marks on states only: keep the automaton as it is.
    bool all_states_uniform = state_acc_only && k == 1 && starts_.size() == 1;
    if (all_states_uniform) {
      detail::BddAutomaton sba = b;
      sba.state_based = true;
      sba.accepting.assign(sba.num_states(), false);
      for (std::size_t q = 0; q < states_.size(); ++q) {
        sba.accepting[q] = (states_[q].acc & required_) != 0;
      }
      for (auto& edges : sba.out) {
        for (detail::BEdge& e : edges) e.acc = 0;
      }
      return Result<Automaton>(detail::ToAutomaton(sba));
    }
    detail::BddAutomaton sba = detail::Degeneralize(b);
    return Result<Automaton>(detail::ToAutomaton(sba));
  }

  static constexpr long long kMaxStates = 1'000'000;
  std::string_view text_;
  const HoaReadOptions& o_;
  std::vector<Token> tokens_;
  std::size_t pos_ = 0;
  int depth_ = 0;
  // At most 500 levels, fewer on a small stack (three frames a level).
  const int max_label_depth_ = NestingLimitForStack(500);
  std::vector<Diagnostic> diags_;
  BddManager m_;
  long long num_states_ = -1;
  std::vector<std::pair<long long, std::size_t>> starts_;
  std::vector<std::string> aps_;
  std::map<std::string, Bdd> aliases_;
  std::map<std::string, std::size_t> alias_places_;  // where each alias is defined
  std::optional<std::size_t> trailing_automaton_;    // a second automaton's offset
  static constexpr int kMaxAccDepth = 64;
  int num_sets_ = 0;
  AccMarks required_ = 0;
  bool have_acceptance_ = false, reject_all_ = false, implicit_labels_ = false;
  std::vector<RawState> states_;
};

}  // namespace

Result<Automaton> ReadHoa(std::string_view text, const HoaReadOptions& options) {
  WorkBudget budget(options.max_work, "reading the automaton", "--max-work");
  BudgetScope scope(&budget);
  try {
    return HoaParser(text, options).Run();
  } catch (const std::exception& e) {  // a label too complex for the BDD budget, or memory
    Diagnostic d;
    d.source = options.source_name;
    d.message = std::string("cannot read the automaton: ") + e.what();
    return Result<Automaton>::Failure({d});
  }
}

}  // namespace rtlplan::automata
