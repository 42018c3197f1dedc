#include "rtlplan/logic/printer.h"
#include "rtlplan/core/stack.h"

#include "rtlplan/logic/parser.h"

#include <cctype>
#include <stdexcept>

namespace rtlplan::logic {
namespace {

// Binding levels, as in the parser; higher binds tighter.
constexpr int kLevelImplies = 1;
constexpr int kLevelOr = 2;
constexpr int kLevelXor = 3;
constexpr int kLevelAnd = 4;
constexpr int kLevelUntil = 5;
constexpr int kLevelUnary = 6;
constexpr int kLevelAtom = 7;

int LevelOf(Op op) {
  switch (op) {
    case Op::kImplies:
    case Op::kEquiv:
      return kLevelImplies;
    case Op::kOr:
      return kLevelOr;
    case Op::kXor:
      return kLevelXor;
    case Op::kAnd:
      return kLevelAnd;
    case Op::kU:
    case Op::kR:
    case Op::kW:
    case Op::kM:
      return kLevelUntil;
    case Op::kNot:
    case Op::kX:
    case Op::kF:
    case Op::kG:
      return kLevelUnary;
    default:
      return kLevelAtom;
  }
}

struct Spelling {
  const char* t = "1";
  const char* f = "0";
  const char* op_not = "!";
  const char* op_x = "X";
  const char* op_f = "F";
  const char* op_g = "G";
  const char* op_and = " & ";
  const char* op_or = " | ";
  const char* op_implies = " -> ";
  const char* op_equiv = " <-> ";
  const char* op_xor = " xor ";
};

const Spelling kSpot{};
const Spelling kUnicode{"⊤", "⊥", "¬", "◯", "◇", "□", " ∧ ", " ∨ ", " → ", " ↔ ", " ⊕ "};

const char* BinarySpelling(Op op, const Spelling& s) {
  switch (op) {
    case Op::kAnd:
      return s.op_and;
    case Op::kOr:
      return s.op_or;
    case Op::kImplies:
      return s.op_implies;
    case Op::kEquiv:
      return s.op_equiv;
    case Op::kXor:
      return s.op_xor;
    case Op::kU:
      return " U ";
    case Op::kR:
      return " R ";
    case Op::kW:
      return " W ";
    default:
      return " M ";
  }
}

// Infix printer with minimal parentheses (Spot and Unicode syntaxes).
void PrintInfix(const Formula& f, const Spelling& s, bool unicode, std::string& out);

void PrintOperand(const Formula& f, int min_level, const Spelling& s, bool unicode,
                  std::string& out) {
  if (LevelOf(f.op()) < min_level) {
    out += '(';
    PrintInfix(f, s, unicode, out);
    out += ')';
  } else {
    PrintInfix(f, s, unicode, out);
  }
}

// Text past kMaxPrintedBytes: refused (see printer.h).
[[noreturn]] void TooLong() {
  throw std::length_error("the formula written out is longer than " +
                          std::to_string(kMaxPrintedBytes >> 20) +
                          " MiB (its equal subformulas are shared in memory, repeated in text)");
}

void CheckLength(const std::string& out) {
  if (out.size() > kMaxPrintedBytes) TooLong();
}

void PrintInfix(const Formula& f, const Spelling& s, bool unicode, std::string& out) {
  StackGuard("printing a formula");
  CheckLength(out);
  switch (f.op()) {
    case Op::kTrue:
      out += s.t;
      return;
    case Op::kFalse:
      out += s.f;
      return;
    case Op::kAp:
      out += unicode ? f.ap_name() : QuoteApName(f.ap_name());
      return;
    case Op::kNot:
    case Op::kX:
    case Op::kF:
    case Op::kG: {
      out += f.op() == Op::kNot ? s.op_not
             : f.op() == Op::kX ? s.op_x
             : f.op() == Op::kF ? s.op_f
                                : s.op_g;
      // "X0" and "F1" are propositions in Spot's syntax: a constant after an operator
      // letter gets a space.
      const Op k = f.child(0).op();
      if (!unicode && f.op() != Op::kNot && (k == Op::kTrue || k == Op::kFalse)) out += ' ';
      PrintOperand(f.child(0), kLevelUnary, s, unicode, out);
      return;
    }
    case Op::kAnd:
    case Op::kOr: {
      // For people, a conjunction inside a disjunction gets parentheses too.
      const int level = LevelOf(f.op());
      const int min_level = unicode && f.op() == Op::kOr ? kLevelAnd + 1 : level + 1;
      for (std::size_t i = 0; i < f.num_children(); ++i) {
        if (i > 0) out += BinarySpelling(f.op(), s);
        PrintOperand(f.child(i), min_level, s, unicode, out);
      }
      return;
    }
    default: {
      // Binary: right-associative levels need parentheses on the left at the same
      // level, left-associative ones on the right.
      const int level = LevelOf(f.op());
      const bool right_assoc = level == kLevelImplies || level == kLevelUntil;
      PrintOperand(f.child(0), right_assoc ? level + 1 : level, s, unicode, out);
      out += BinarySpelling(f.op(), s);
      PrintOperand(f.child(1), right_assoc ? level : level + 1, s, unicode, out);
      return;
    }
  }
}

// spin: every binary operator parenthesised; W, M and xor expanded.
void PrintSpin(const Formula& f, std::string& out) {
  StackGuard("printing a formula");
  CheckLength(out);
  auto bin = [&](const Formula& a, const char* op, const Formula& b) {
    out += '(';
    PrintSpin(a, out);
    out += op;
    PrintSpin(b, out);
    out += ')';
  };
  switch (f.op()) {
    case Op::kTrue:
      out += "true";
      return;
    case Op::kFalse:
      out += "false";
      return;
    case Op::kAp:
      out += f.ap_name();
      return;
    case Op::kNot:
      out += "!";
      PrintSpin(f.child(0), out);
      return;
    case Op::kX:  // spin reads "Xp" as one name
      out += "X(";
      PrintSpin(f.child(0), out);
      out += ')';
      return;
    case Op::kF:
      out += "<>";
      PrintSpin(f.child(0), out);
      return;
    case Op::kG:
      out += "[]";
      PrintSpin(f.child(0), out);
      return;
    case Op::kAnd:
    case Op::kOr:
      out += '(';
      for (std::size_t i = 0; i < f.num_children(); ++i) {
        if (i > 0) out += f.op() == Op::kAnd ? " && " : " || ";
        PrintSpin(f.child(i), out);
      }
      out += ')';
      return;
    case Op::kImplies:
      bin(f.child(0), " -> ", f.child(1));
      return;
    case Op::kEquiv:
      bin(f.child(0), " <-> ", f.child(1));
      return;
    case Op::kXor:
      out += "!";
      bin(f.child(0), " <-> ", f.child(1));
      return;
    case Op::kU:
      bin(f.child(0), " U ", f.child(1));
      return;
    case Op::kR:
      bin(f.child(0), " V ", f.child(1));
      return;
    case Op::kW:  // a W b = (a U b) || []a
      out += '(';
      bin(f.child(0), " U ", f.child(1));
      out += " || []";
      PrintSpin(f.child(0), out);
      out += ')';
      return;
    case Op::kM:  // a M b = b U (a && b)
      out += '(';
      PrintSpin(f.child(1), out);
      out += " U ";
      bin(f.child(0), " && ", f.child(1));
      out += ')';
      return;
  }
}

}  // namespace

// Plain when Spot's lexer reads the name back, where an operand is expected, as
// this one proposition.
std::string QuoteApName(std::string_view name) {
  const std::vector<Lexeme> tokens = Lex(name);
  const bool plain = tokens.size() == 2 && tokens[0].kind == Lexeme::Kind::kAp &&
                     tokens[0].offset == 0 && tokens[0].length == name.size() && !name.empty() &&
                     name[0] != '"';
  if (plain) return std::string(name);
  std::string out = "\"";
  for (const char c : name) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  out += '"';
  return out;
}

std::string ToString(const Formula& f, Syntax syntax) {
  // Every node prints at least one byte: a tree this large is refused before any is written.
  if (f.tree_size() > kMaxPrintedBytes) TooLong();
  std::string out;
  switch (syntax) {
    case Syntax::kSpot:
      PrintInfix(f, kSpot, false, out);
      break;
    case Syntax::kUnicode:
      PrintInfix(f, kUnicode, true, out);
      break;
    case Syntax::kSpin:
      PrintSpin(f, out);
      break;
  }
  return out;
}

bool ParseSyntaxName(std::string_view name, Syntax& out) noexcept {
  if (name == "spot") {
    out = Syntax::kSpot;
  } else if (name == "spin") {
    out = Syntax::kSpin;
  } else if (name == "unicode") {
    out = Syntax::kUnicode;
  } else {
    return false;
  }
  return true;
}

}  // namespace rtlplan::logic
