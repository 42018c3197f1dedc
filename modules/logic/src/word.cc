#include "rtlplan/logic/word.h"

#include <algorithm>
#include <cctype>
#include <stdexcept>
#include <unordered_map>

#include "rtlplan/logic/printer.h"

namespace rtlplan::logic {
namespace {

// Bottom-up evaluation over the lasso's positions, memoised per node.
class Evaluator {
 public:
  explicit Evaluator(const LassoWord& w) : word_(w) {
    if (w.cycle.empty())
      throw std::invalid_argument("Evaluate: the word's cycle must not be empty");
    if (w.aps.size() > 64) {
      throw std::invalid_argument("Evaluate: at most 64 propositions (got " +
                                  std::to_string(w.aps.size()) + ")");
    }
    n_ = w.prefix.size() + w.cycle.size();
    loop_ = w.prefix.size();
    for (std::size_t i = 0; i < w.aps.size(); ++i) index_.emplace(w.aps[i], static_cast<int>(i));
  }

  // Bottom-up with a stack of its own: every child is evaluated before its parent, so that
  // Compute finds each child's values made and a formula nested thousands deep (a chain of
  // 999 X) needs no call stack, whatever the thread's (a sanitized build's frames are
  // several times larger).
  const std::vector<bool>& Values(const Formula& f) {
    if (auto it = memo_.find(f); it != memo_.end()) return it->second;
    std::vector<std::pair<Formula, std::size_t>> pending;  // a formula, its next child
    pending.emplace_back(f, 0);
    while (!pending.empty()) {
      const Formula g = pending.back().first;
      const std::size_t next = pending.back().second;
      if (next < g.num_children()) {
        ++pending.back().second;
        const Formula c = g.child(next);
        if (memo_.find(c) == memo_.end()) pending.emplace_back(c, 0);
        continue;
      }
      pending.pop_back();
      if (memo_.find(g) == memo_.end()) {
        std::vector<bool> v = Compute(g);
        memo_.emplace(g, std::move(v));
      }
    }
    return memo_.find(f)->second;
  }

 private:
  Letter LetterAt(std::size_t i) const {
    return i < loop_ ? word_.prefix[i] : word_.cycle[i - loop_];
  }
  std::size_t Next(std::size_t i) const { return i + 1 < n_ ? i + 1 : loop_; }

  // Fixpoint of v[i] = hold[i] || (go[i] && v[next(i)]) (least: start false) or
  // v[i] = hold[i] && (go[i] || v[next(i)]) (greatest: start true), iterated backwards
  // until nothing changes.
  std::vector<bool> Fixpoint(const std::vector<bool>& a, const std::vector<bool>& b, bool least,
                             bool until_shape) {
    std::vector<bool> v(n_, !least);
    bool changed = true;
    while (changed) {
      changed = false;
      for (std::size_t k = n_; k-- > 0;) {
        const bool next = v[Next(k)];
        const bool value = until_shape ? (b[k] || (a[k] && next)) : (b[k] && (a[k] || next));
        if (value != v[k]) {
          v[k] = value;
          changed = true;
        }
      }
    }
    return v;
  }

  std::vector<bool> Compute(const Formula& f) {
    std::vector<bool> v(n_, false);
    switch (f.op()) {
      case Op::kTrue:
        v.assign(n_, true);
        return v;
      case Op::kFalse:
        return v;
      case Op::kAp: {
        auto it = index_.find(f.ap_name());
        if (it == index_.end()) return v;
        const Letter bit = Letter{1} << it->second;
        for (std::size_t i = 0; i < n_; ++i) v[i] = (LetterAt(i) & bit) != 0;
        return v;
      }
      case Op::kNot: {
        const auto& a = Values(f.child(0));
        for (std::size_t i = 0; i < n_; ++i) v[i] = !a[i];
        return v;
      }
      case Op::kAnd:
      case Op::kOr: {
        const bool is_and = f.op() == Op::kAnd;
        v.assign(n_, is_and);
        for (std::size_t c = 0; c < f.num_children(); ++c) {
          const auto& a = Values(f.child(c));
          for (std::size_t i = 0; i < n_; ++i) v[i] = is_and ? (v[i] && a[i]) : (v[i] || a[i]);
        }
        return v;
      }
      case Op::kImplies:
      case Op::kEquiv:
      case Op::kXor: {
        const auto& a = Values(f.child(0));
        const auto& b = Values(f.child(1));
        for (std::size_t i = 0; i < n_; ++i) {
          v[i] = f.op() == Op::kImplies ? (!a[i] || b[i])
                 : f.op() == Op::kEquiv ? (a[i] == b[i])
                                        : (a[i] != b[i]);
        }
        return v;
      }
      case Op::kX: {
        const auto& a = Values(f.child(0));
        for (std::size_t i = 0; i < n_; ++i) v[i] = a[Next(i)];
        return v;
      }
      case Op::kF: {
        const std::vector<bool> t(n_, true);
        return Fixpoint(t, Values(f.child(0)), true, true);
      }
      case Op::kG: {
        const std::vector<bool> none(n_, false);
        return Fixpoint(none, Values(f.child(0)), false, false);
      }
      case Op::kU:  // least:  b | (a & X(a U b))
        return Fixpoint(Values(f.child(0)), Values(f.child(1)), true, true);
      case Op::kW:  // greatest: b | (a & X(a W b))
        return Fixpoint(Values(f.child(0)), Values(f.child(1)), false, true);
      case Op::kR:  // greatest: b & (a | X(a R b))
        return Fixpoint(Values(f.child(0)), Values(f.child(1)), false, false);
      case Op::kM:  // least:  b & (a | X(a M b))
        return Fixpoint(Values(f.child(0)), Values(f.child(1)), true, false);
    }
    return v;
  }

  const LassoWord& word_;
  std::size_t n_ = 0;
  std::size_t loop_ = 0;
  std::unordered_map<std::string, int> index_;
  std::unordered_map<Formula, std::vector<bool>, FormulaHash> memo_;
};

}  // namespace

std::vector<bool> EvaluateAllPositions(const Formula& f, const LassoWord& word) {
  Evaluator e(word);
  return e.Values(f);
}

bool Evaluate(const Formula& f, const LassoWord& word) {
  Evaluator e(word);
  return e.Values(f)[0];
}

Result<LassoWord> ParseWord(std::string_view text, std::vector<std::string> known_aps,
                            std::string_view source_name, bool only_known) {
  LassoWord w;
  w.aps = std::move(known_aps);
  const std::size_t known = w.aps.size();
  std::vector<Diagnostic> diags;
  const LineIndex lines(text);  // (a diagnostic per letter of a long word: no rescans)
  auto error = [&](std::size_t offset, std::size_t length, std::string message) {
    Diagnostic d;
    d.source = std::string(source_name);
    d.location = lines.At(offset);
    d.length = static_cast<int>(std::max<std::size_t>(1, length));
    d.message = std::move(message);
    diags.push_back(std::move(d));
  };
  auto index_of = [&](const std::string& name) {
    auto it = std::find(w.aps.begin(), w.aps.end(), name);
    if (it != w.aps.end()) return static_cast<int>(it - w.aps.begin());
    w.aps.push_back(name);
    return static_cast<int>(w.aps.size() - 1);
  };
  std::size_t i = 0;
  auto skip_space = [&] {
    while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
  };
  // letter := '{}' | literal ('&' literal)*;  literal := '!'? name
  auto parse_letter = [&](Letter& out) {
    out = 0;
    Letter mentioned_false = 0;
    skip_space();
    if (text.substr(i, 2) == "{}") {
      i += 2;
      return;
    }
    while (true) {
      skip_space();
      bool negated = false;
      while (i < text.size() && (text[i] == '!' || text[i] == '~')) {
        negated = !negated;
        ++i;
        skip_space();
      }
      const std::size_t start = i;
      std::string name;
      if (i < text.size() && text[i] == '"') {
        ++i;
        while (i < text.size() && text[i] != '"') name += text[i++];
        if (i < text.size())
          ++i;
        else
          error(start, 1, "unterminated quoted proposition");
      } else {
        while (i < text.size() && (std::isalnum(static_cast<unsigned char>(text[i])) ||
                                   text[i] == '_' || text[i] == '.')) {
          name += text[i++];
        }
      }
      if (name.empty()) {
        error(i, 1,
              i < text.size() ? "expected a proposition, found '" + std::string(1, text[i]) + "'"
                              : "expected a proposition at the end of the word");
        // Skip to the next separator to recover.
        while (i < text.size() && text[i] != ';' && text[i] != '}') ++i;
        return;
      }
      if (name == "cycle") {
        error(start, name.size(), "'cycle' must be followed by '{'");
        return;
      }
      const int bit = index_of(name);
      if (only_known && static_cast<std::size_t>(bit) >= known) {
        error(start, name.size(),
              "'" + name +
                  "' is not a proposition of the formula (it would only ever be false "
                  "there; a typo?)");
      }
      if (bit >= 64) {
        error(start, name.size(), "a word can name at most 64 propositions");
      } else {
        const Letter mask = Letter{1} << bit;
        if (((negated ? out : mentioned_false) & mask) != 0) {
          error(start, name.size(), "'" + name + "' is both true and false in this letter");
        }
        (negated ? mentioned_false : out) |= mask;
      }
      skip_space();
      if (i < text.size() && text[i] == '&') {
        ++i;
        if (i < text.size() && text[i] == '&') ++i;
        continue;
      }
      return;
    }
  };
  bool in_cycle = false, saw_cycle = false;
  while (true) {
    skip_space();
    if (i >= text.size()) break;
    if (!in_cycle && text.substr(i, 5) == "cycle") {
      const std::size_t at = i;
      i += 5;
      skip_space();
      if (i < text.size() && text[i] == '{') {
        if (saw_cycle) error(at, 5, "a word has a single cycle");
        ++i;
        in_cycle = saw_cycle = true;
        continue;
      }
      i = at;  // a proposition that happens to start with "cycle"
    }
    if (in_cycle) {
      skip_space();
      if (i < text.size() && text[i] == '}') {
        ++i;
        in_cycle = false;
        skip_space();
        if (i < text.size()) error(i, text.size() - i, "nothing may follow the cycle");
        break;
      }
    }
    Letter letter = 0;
    parse_letter(letter);
    (in_cycle ? w.cycle : w.prefix).push_back(letter);
    skip_space();
    if (i < text.size() && text[i] == ';') {
      ++i;
      continue;
    }
    if (i < text.size() && text[i] == '}' && in_cycle) continue;
    if (i < text.size()) {
      error(i, 1, "expected ';' between letters, found '" + std::string(1, text[i]) + "'");
      ++i;
    }
  }
  if (in_cycle) error(text.size(), 1, "missing '}' at the end of the cycle");
  if (!saw_cycle) {
    error(text.size(), 1, "a word needs a cycle: add 'cycle{...}' at the end");
  } else if (w.cycle.empty()) {
    error(text.size(), 1, "the cycle must hold at least one letter");
  }
  if (HasErrors(diags)) return Result<LassoWord>::Failure(std::move(diags));
  return Result<LassoWord>(std::move(w), std::move(diags));
}

std::string ToString(const LassoWord& word) {
  auto letter = [&](Letter l) {
    std::string s;
    for (std::size_t i = 0; i < word.aps.size(); ++i) {
      if (!s.empty()) s += " & ";
      if ((l & (Letter{1} << i)) == 0) s += '!';
      s += QuoteApName(word.aps[i]);
    }
    return s.empty() ? std::string("{}") : s;
  };
  std::string out;
  for (const Letter l : word.prefix) out += letter(l) + "; ";
  out += "cycle{";
  for (std::size_t i = 0; i < word.cycle.size(); ++i) {
    if (i > 0) out += "; ";
    out += letter(word.cycle[i]);
  }
  out += "}";
  return out;
}

LassoWord RandomWord(const std::vector<std::string>& aps, int max_prefix, int max_cycle,
                     std::mt19937_64& rng) {
  LassoWord w;
  w.aps = aps;
  const Letter mask = aps.size() >= 64 ? ~Letter{0} : ((Letter{1} << aps.size()) - 1);
  std::uniform_int_distribution<int> prefix_len(0, std::max(0, max_prefix));
  std::uniform_int_distribution<int> cycle_len(1, std::max(1, max_cycle));
  const int p = prefix_len(rng), c = cycle_len(rng);
  for (int i = 0; i < p; ++i) w.prefix.push_back(rng() & mask);
  for (int i = 0; i < c; ++i) w.cycle.push_back(rng() & mask);
  return w;
}

}  // namespace rtlplan::logic
