#include "rtlplan/logic/parser.h"

#include "rtlplan/core/stack.h"

#include <algorithm>
#include <cctype>
#include <stdexcept>
#include <utility>

namespace rtlplan::logic {
namespace {

using Tok = Lexeme::Kind;
using Token = Lexeme;

// Binding level of a binary token, 0 if not binary.
int Level(Tok t) {
  switch (t) {
    case Tok::kImplies:
    case Tok::kEquiv:
      return 1;
    case Tok::kOr:
      return 2;
    case Tok::kXor:
      return 3;
    case Tok::kAnd:
      return 4;
    case Tok::kU:
    case Tok::kR:
    case Tok::kW:
    case Tok::kM:
      return 5;
    default:
      return 0;
  }
}
bool RightAssociative(Tok t) { return Level(t) == 1 || Level(t) == 5; }
bool StartsOperand(Tok t) {
  return t == Tok::kLParen || t == Tok::kTrue || t == Tok::kFalse || t == Tok::kAp ||
         t == Tok::kNot || t == Tok::kX || t == Tok::kF || t == Tok::kG;
}

Op BinaryOp(Tok t) {
  switch (t) {
    case Tok::kAnd:
      return Op::kAnd;
    case Tok::kOr:
      return Op::kOr;
    case Tok::kImplies:
      return Op::kImplies;
    case Tok::kEquiv:
      return Op::kEquiv;
    case Tok::kXor:
      return Op::kXor;
    case Tok::kU:
      return Op::kU;
    case Tok::kR:
      return Op::kR;
    case Tok::kW:
      return Op::kW;
    default:
      return Op::kM;
  }
}

// --- The lexer: Spot's lexical rules (parser.h) ------------------------------

struct LexError {
  std::size_t offset = 0, length = 1;
  std::string message;
  bool operand = false;  // the bytes stand where a proposition would: the parser reads one
};

bool IsNameChar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.';
}
bool IsAsciiLetter(char c) { return std::isalpha(static_cast<unsigned char>(c)) != 0; }
// Letters a name may start with where an operand is expected: all but F, G, X.
bool StartsName(char c) {
  return (IsAsciiLetter(c) || c == '_' || c == '.') && c != 'F' && c != 'G' && c != 'X';
}
// Right after a proposition or ')': M, R, U, V, W cannot start one either.
bool StartsNameAfterOperand(char c) {
  return StartsName(c) && c != 'M' && c != 'R' && c != 'U' && c != 'V' && c != 'W';
}
bool NameTailAfterOperand(char c) { return IsNameChar(c) && c != 'F' && c != 'G' && c != 'X'; }

bool EqualsNoCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(a[i])) != b[i]) return false;
  }
  return true;
}

void LexText(std::string_view text, std::vector<Token>& tokens, std::vector<LexError>& errors) {
  struct Spelling {
    std::string_view text;
    Tok tok;
  };
  // Operators, longest spellings first where one is a prefix of another.
  static const Spelling kSpellings[] = {
      {"<-->", Tok::kEquiv},     {"<->", Tok::kEquiv},      {"<=>", Tok::kEquiv},
      {"\u2194", Tok::kEquiv},   {"\u21d4", Tok::kEquiv},   {"-->", Tok::kImplies},
      {"->", Tok::kImplies},     {"=>", Tok::kImplies},     {"\u2192", Tok::kImplies},
      {"\u27f6", Tok::kImplies}, {"\u21d2", Tok::kImplies}, {"\u27f9", Tok::kImplies},
      {"&&", Tok::kAnd},         {"/\\", Tok::kAnd},        {"\u2227", Tok::kAnd},
      {"\u2229", Tok::kAnd},     {"&", Tok::kAnd},          {"||", Tok::kOr},
      {"\\/", Tok::kOr},         {"\u2228", Tok::kOr},      {"\u222a", Tok::kOr},
      {"|", Tok::kOr},           {"+", Tok::kOr},           {"^", Tok::kXor},
      {"\u2295", Tok::kXor},     {"[]", Tok::kG},           {"\u25a1", Tok::kG},
      {"\u2b1c", Tok::kG},       {"\u25fb", Tok::kG},       {"<>", Tok::kF},
      {"\u25c7", Tok::kF},       {"\u22c4", Tok::kF},       {"\u2662", Tok::kF},
      {"()", Tok::kX},           {"\u25cb", Tok::kX},       {"\u25ef", Tok::kX},
      {"!", Tok::kNot},          {"~", Tok::kNot},          {"\u00ac", Tok::kNot},
      {"\u22a4", Tok::kTrue},    {"\u22a5", Tok::kFalse},   {"(", Tok::kLParen},
      {")", Tok::kRParen},
  };
  std::size_t i = 0;
  const std::size_t n = text.size();
  bool after_operand = false;  // Spot's not_prop start condition
  auto push = [&](Tok kind, std::size_t offset, std::size_t length, std::string t) {
    tokens.push_back(Token{kind, offset, length, std::move(t)});
    after_operand = kind == Tok::kAp || kind == Tok::kRParen;
  };
  auto error = [&](std::size_t offset, std::size_t length, std::string message,
                   bool operand = false) {
    errors.push_back({offset, length, std::move(message), operand});
    tokens.push_back(Token{Tok::kError, offset, length, std::string(text.substr(offset, length))});
  };
  while (i < n) {
    const char c = text[i];
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v') {
      ++i;
      continue;
    }
    // Comments, which nest.
    if (text.substr(i, 2) == "/*") {
      const std::size_t open = i;
      int level = 0;
      while (i < n) {
        if (text.substr(i, 2) == "/*") {
          ++level;
          i += 2;
        } else if (text.substr(i, 2) == "*/") {
          i += 2;
          if (--level == 0) break;
        } else {
          ++i;
        }
      }
      if (level > 0) error(open, 2, "unclosed comment (missing '*/')");
      continue;
    }
    if (c == '"') {
      // A quoted proposition: a backslash takes the next byte as it is.
      const std::size_t open = i++;
      std::string name;
      while (i < n && text[i] != '"') {
        if (text[i] == '\\' && i + 1 < n) ++i;
        name += text[i++];
      }
      if (i >= n) {
        error(open, i - open, "unterminated quoted atomic proposition (missing closing '\"')",
              true);
        continue;
      }
      ++i;
      if (name.empty()) {
        error(open, i - open, "empty atomic proposition name \"\"", true);
        continue;
      }
      push(Tok::kAp, open, i - open, std::move(name));
      continue;
    }
    // Names: a proposition, a constant or a word operator; the longest reading wins.
    if (IsNameChar(c)) {
      std::size_t name_end = i;  // end of the longest proposition reading (i: none)
      if (!after_operand) {
        if (StartsName(c)) {
          name_end = i + 1;
          while (name_end < n && IsNameChar(text[name_end])) ++name_end;
        } else if ((c == 'F' || c == 'G' || c == 'X') && i + 1 < n &&
                   std::isdigit(static_cast<unsigned char>(text[i + 1]))) {
          name_end = i + 2;
          while (name_end < n && IsNameChar(text[name_end])) ++name_end;
        }
      } else if (StartsNameAfterOperand(c)) {
        // Spot's two rules: the rest without F, G, X; or a second character without
        // them and then anything.
        std::size_t a = i + 1;
        while (a < n && NameTailAfterOperand(text[a])) ++a;
        std::size_t b = i;
        if (i + 1 < n && NameTailAfterOperand(text[i + 1])) {
          b = i + 2;
          while (b < n && IsNameChar(text[b])) ++b;
        }
        name_end = std::max(a, b);
      }
      // Fixed words and one-letter operators (rules listed before the names: a tie
      // goes to them).
      Tok word = Tok::kError;
      std::size_t word_len = 0;
      std::size_t run = i;  // the words are at most 5 letters: look no further (linear)
      while (run < n && run - i < 5 && IsAsciiLetter(text[run])) ++run;
      const std::string_view letters = text.substr(i, run - i);
      if (letters.size() >= 4 && EqualsNoCase(letters.substr(0, 4), "true")) {
        word = Tok::kTrue, word_len = 4;
      }
      if (letters.size() >= 5 && EqualsNoCase(letters.substr(0, 5), "false")) {
        word = Tok::kFalse, word_len = 5;
      }
      if (word == Tok::kError && letters.substr(0, 3) == "xor") word = Tok::kXor, word_len = 3;
      if (word == Tok::kError && c == '1') word = Tok::kTrue, word_len = 1;
      if (word == Tok::kError && c == '0') word = Tok::kFalse, word_len = 1;
      if (word == Tok::kError) {
        switch (c) {
          case 'F':
            word = Tok::kF;
            break;
          case 'G':
            word = Tok::kG;
            break;
          case 'X':
            word = Tok::kX;
            break;
          case 'U':
            word = Tok::kU;
            break;
          case 'R':
          case 'V':
            word = Tok::kR;
            break;
          case 'W':
            word = Tok::kW;
            break;
          case 'M':
            word = Tok::kM;
            break;
          default:
            break;
        }
        if (word != Tok::kError) word_len = 1;
      }
      const std::size_t name_len = name_end - i;
      if (name_len > word_len) {
        push(Tok::kAp, i, name_len, std::string(text.substr(i, name_len)));
        i = name_end;
        continue;
      }
      if (word != Tok::kError) {
        // X[...], F[...], G[...] (bounded operators) are not LTL.
        if (word_len == 1 && (c == 'X' || c == 'F' || c == 'G')) {
          std::size_t j = i + 1;
          while (j < n && (text[j] == ' ' || text[j] == '\t' || text[j] == '\n' || text[j] == '\r'))
            ++j;
          if (j < n && text[j] == '[' && !(j + 1 < n && text[j + 1] == ']')) {
            // One error for the whole bound, then the operator read without it, so that
            // the rest of the formula is checked as if the bound were not there.
            const std::size_t close = text.find(']', j);
            const bool whole =
                close != std::string_view::npos && close - j <= 64 &&
                text.substr(j + 1, close - j - 1).find_first_of("()[") == std::string_view::npos;
            const std::size_t end = whole ? close + 1 : j + 1;
            error(i, end - i,
                  "'" + std::string(text.substr(i, end - i)) +
                      "' (a bounded operator) is not LTL; read here as " + c +
                      (c == 'F' ? ": a deadline belongs in a reach behaviour of the spec "
                                  "({reach: TARGET, epsilon: E, speed: V}: its t* is the "
                                  "distance over the speed), which the motion planner keeps"
                                : ""));
            push(word, i, word_len, std::string(text.substr(i, word_len)));
            i = end;
            continue;
          }
        }
        push(word, i, word_len, std::string(text.substr(i, word_len)));
        i += word_len;
        continue;
      }
      // Digits with more name characters: no proposition starts with a digit.
      std::size_t j = i;
      while (j < n && IsNameChar(text[j])) ++j;
      if (std::isdigit(static_cast<unsigned char>(c))) {
        error(i, j - i,
              "'" + std::string(text.substr(i, j - i)) +
                  "' is not a valid atomic proposition (a name starts with a letter, '_' or "
                  "'.'); quote it as \"" +
                  std::string(text.substr(i, j - i)) + "\"",
              true);
      } else {
        error(i, j - i,
              "a proposition cannot start right after another operand here: '" +
                  std::string(text.substr(i, j - i)) + "'");
      }
      i = j;
      continue;
    }
    bool matched = false;
    for (const Spelling& s : kSpellings) {
      if (text.substr(i, s.text.size()) == s.text) {
        push(s.tok, i, s.text.size(), std::string(s.text));
        i += s.text.size();
        matched = true;
        break;
      }
    }
    if (matched) continue;
    // Nothing valid starts here: say what was probably meant, then skip.
    std::string message;
    std::size_t len = 1;
    if (text.substr(i, 2) == "<=") {
      message = "unexpected '<='; did you mean '<=>' or '->'?";
      len = 2;
    } else if (c == '=') {
      message = "unexpected '='; did you mean '->' or '<->'?";
    } else if (c == '-') {
      message = "unexpected '-'; did you mean '->'?";
    } else if (c == '<') {
      message = "unexpected '<'; did you mean '<->' or '<>'?";
    } else if (c == '{' || c == '}' || c == '[' || c == ']' || c == ';' || c == ':' || c == '*' ||
               c == '#') {
      message =
          std::string("unexpected '") + c + "' (SERE and PSL operators are not supported; use LTL)";
    } else if (static_cast<unsigned char>(c) >= 0x80) {
      while (i + len < n && (static_cast<unsigned char>(text[i + len]) & 0xC0) == 0x80) ++len;
      message = "unexpected non-ASCII character; quote propositions with such names";
    } else if (std::isprint(static_cast<unsigned char>(c))) {
      message = std::string("unexpected character '") + c + "'";
    } else {
      message = "unexpected control character (byte " +
                std::to_string(static_cast<unsigned char>(c)) + ")";
    }
    error(i, len, message);
    i += len;
  }
  tokens.push_back(Token{Tok::kEnd, n, 0, ""});
}

class Parser {
 public:
  // The nesting limit: the option's, or less when this thread's stack is small (each level
  // of the formula costs stack here and in every recursive pass over it later).
  Parser(std::string_view text, const ParseOptions& options)
      : text_(text), options_(options), max_depth_(NestingLimitForStack(options.max_depth)) {}

  ParseResult Run() {
    ParseResult result;
    result.input = std::string(text_);
    Lex();
    result.formula = ParseTop();
    std::stable_sort(diagnostics_.begin(), diagnostics_.end(),
                     [](const Diagnostic& a, const Diagnostic& b) {
                       return std::pair(a.location.line, a.location.column) <
                              std::pair(b.location.line, b.location.column);
                     });
    result.diagnostics = std::move(diagnostics_);
    result.aps = std::move(aps_);
    return result;
  }

 private:
  // --- Diagnostics ---------------------------------------------------------

  // Linear in the number of calls: line starts are found once.
  SourceLocation Where(std::size_t offset) const {
    offset = std::min(offset, text_.size());
    if (options_.source_map != nullptr && offset < options_.source_map->size()) {
      return (*options_.source_map)[offset];
    }
    if (line_starts_.empty()) {
      line_starts_.push_back(0);
      for (std::size_t i = 0; i < text_.size(); ++i) {
        if (text_[i] == '\n') line_starts_.push_back(i + 1);
      }
    }
    const auto it = std::upper_bound(line_starts_.begin(), line_starts_.end(), offset);
    const std::size_t line = static_cast<std::size_t>(it - line_starts_.begin());
    SourceLocation loc{static_cast<int>(line),
                       static_cast<int>(offset - line_starts_[line - 1] + 1)};
    if (loc.line == 1) loc.column += options_.first_column - 1;
    loc.line += options_.first_line - 1;
    return loc;
  }

  void Error(std::size_t offset, std::size_t length, std::string message,
             std::size_t related_offset = std::string_view::npos) {
    Diagnostic d;
    d.source = options_.source_name;
    d.location = Where(offset);
    d.length = static_cast<int>(std::max<std::size_t>(1, length));
    d.severity = Severity::kError;
    d.message = std::move(message);
    if (related_offset != std::string_view::npos) d.related = Where(related_offset);
    diagnostics_.push_back(std::move(d));
  }

  static std::string Describe(const Token& t) {
    switch (t.kind) {
      case Tok::kEnd:
        return "the end of the formula";
      case Tok::kAp:
        return "'" + t.text + "'";
      default:
        return "'" + t.text + "'";
    }
  }

  // --- Lexer -----------------------------------------------------------------

  void Lex() {
    std::vector<LexError> errors;
    LexText(text_, tokens_, errors);
    // Bytes where a proposition would stand are read as one (so that one mistake
    // gives one message); the grammar never sees the others.
    std::size_t next_error = 0;
    for (Token& t : tokens_) {
      if (t.kind != Tok::kError) continue;
      while (next_error < errors.size() && errors[next_error].offset < t.offset) ++next_error;
      if (next_error < errors.size() && errors[next_error].offset == t.offset &&
          errors[next_error].operand) {
        t.kind = Tok::kAp;
        t.text = "\x01";  // a name no declaration has: never reported as undeclared
      }
    }
    for (LexError& e : errors) Error(e.offset, e.length, std::move(e.message));
    tokens_.erase(std::remove_if(tokens_.begin(), tokens_.end(),
                                 [](const Token& t) { return t.kind == Tok::kError; }),
                  tokens_.end());
  }

  // --- Grammar -------------------------------------------------------------------

  const Token& Peek() const { return tokens_[pos_]; }
  const Token& Advance() {
    const Token& t = tokens_[pos_];
    if (t.kind != Tok::kEnd) ++pos_;
    return t;
  }

  // Refuses nesting past the limit once, then skips the rest of the input.
  bool TooDeep(std::size_t offset) {
    if (depth_ <= max_depth_) return false;
    if (!too_deep_) {
      Error(offset, 1,
            "formula nested too deeply (more than " + std::to_string(max_depth_) + " levels" +
                (max_depth_ < options_.max_depth
                     ? ", as many as the stack left to this thread takes: " +
                           std::to_string(StackLeft() >> 10) + " KB"
                     : std::string()) +
                ")");
      too_deep_ = true;
    }
    pos_ = tokens_.size() - 1;
    return true;
  }

  Formula ParseTop() {
    if (Peek().kind == Tok::kEnd) {
      if (diagnostics_.empty()) Error(0, 1, "empty formula");
      return Formula::False();
    }
    // Closing parentheses before anything else can only be stray.
    while (Peek().kind == Tok::kRParen) {
      const Token& t = Advance();
      Error(t.offset, t.length, "unmatched ')'");
    }
    if (Peek().kind == Tok::kEnd) return Formula::False();
    Formula f = ParseBinary(0, nullptr);
    while (Peek().kind != Tok::kEnd) {
      const Token& t = Advance();
      Error(t.offset, t.length,
            t.kind == Tok::kRParen ? "unmatched ')'" : "unexpected " + Describe(t));
      f = ContinueBinary(std::move(f), 0);
    }
    return f;
  }

  Formula ParseBinary(int min_level, const Token* context) {
    Formula left = ParseUnary(context);
    return ContinueBinary(std::move(left), min_level);
  }

  Formula ContinueBinary(Formula left, int min_level) {
    while (true) {
      const Token& t = Peek();
      const int level = Level(t.kind);
      if (level > 0) {
        if (level < min_level) return left;
        const Token op = Advance();
        if (op.kind == Tok::kAnd || op.kind == Tok::kOr) {
          // Collect the whole chain and build the n-ary node once.
          std::vector<Formula> operands{std::move(left)};
          operands.push_back(ParseBinary(level + 1, &op));
          while (Peek().kind == op.kind) {
            const Token again = Advance();
            operands.push_back(ParseBinary(level + 1, &again));
          }
          left = op.kind == Tok::kAnd ? Formula::And(std::move(operands))
                                      : Formula::Or(std::move(operands));
        } else {
          // A right operand at the same level recurses once per operator of the chain:
          // count it as nesting before recursing.
          const bool nests = RightAssociative(op.kind);
          if (nests) {
            ++depth_;
            if (TooDeep(op.offset)) {
              --depth_;
              return left;
            }
          }
          Formula right = ParseBinary(nests ? level : level + 1, &op);
          if (nests) --depth_;
          left = Formula::Make(BinaryOp(op.kind), {std::move(left), std::move(right)});
        }
        if (static_cast<int>(left.depth()) > max_depth_ + 1) {
          depth_ = max_depth_ + 1;
          TooDeep(op.offset);
          depth_ = 0;
          return left;
        }
        continue;
      }
      if (min_level == 0 && StartsOperand(t.kind)) {
        // Two operands side by side: report, then read them as a conjunction.
        Error(t.offset, t.length, "missing operator before " + Describe(t));
        const Token glue{Tok::kAnd, t.offset, 0, "&"};
        Formula right = ParseBinary(Level(Tok::kAnd) + 1, &glue);
        left = Formula::And(std::move(left), std::move(right));
        continue;
      }
      return left;
    }
  }

  Formula ParseUnary(const Token* context) {
    const Token& t = Peek();
    if (t.kind == Tok::kNot || t.kind == Tok::kX || t.kind == Tok::kF || t.kind == Tok::kG) {
      const Token op = Advance();
      ++depth_;
      if (TooDeep(op.offset)) {
        --depth_;
        return Formula::False();
      }
      Formula operand = ParseUnary(&op);
      --depth_;
      switch (op.kind) {
        case Tok::kNot:
          return Formula::Not(std::move(operand));
        case Tok::kX:
          return Formula::X(std::move(operand));
        case Tok::kF:
          return Formula::F(std::move(operand));
        default:
          return Formula::G(std::move(operand));
      }
    }
    return ParsePrimary(context);
  }

  Formula ParsePrimary(const Token* context) {
    const Token& t = Peek();
    switch (t.kind) {
      case Tok::kAp: {
        Formula f = Formula::Ap(t.text);
        if (t.text != "\x01") aps_.push_back({t.text, Where(t.offset), static_cast<int>(t.length)});
        Advance();
        return f;
      }
      case Tok::kTrue:
        Advance();
        return Formula::True();
      case Tok::kFalse:
        Advance();
        return Formula::False();
      case Tok::kLParen: {
        const Token open = Advance();
        ++depth_;
        if (TooDeep(open.offset)) {
          --depth_;
          return Formula::False();
        }
        Formula inner = ParseBinary(0, &open);
        --depth_;
        if (Peek().kind == Tok::kRParen) {
          Advance();
        } else if (!too_deep_) {
          const Token& at = Peek();
          const SourceLocation o = Where(open.offset);
          Error(at.offset, at.length,
                "expected ')' to close the '(' at " +
                    (o.line == Where(at.offset).line ? "column " + std::to_string(o.column)
                                                     : "line " + std::to_string(o.line) +
                                                           ", column " + std::to_string(o.column)),
                open.offset);
        }
        return inner;
      }
      default:
        break;
    }
    // No operand here: say which operator lacks one, insert `false`, consume nothing.
    if (too_deep_) return Formula::False();
    // "(" then the end: the missing ')' is reported by the caller.
    if (context != nullptr && context->kind == Tok::kLParen && t.kind == Tok::kEnd) {
      return Formula::False();
    }
    std::string message;
    if (context == nullptr) {
      message = Level(t.kind) > 0 ? "missing left operand for '" + t.text + "'"
                                  : "expected a formula, found " + Describe(t);
    } else if (context->kind == Tok::kLParen) {
      message = t.kind == Tok::kRParen ? "empty parentheses"
                : Level(t.kind) > 0    ? "missing left operand for '" + t.text + "'"
                                       : "expected a formula, found " + Describe(t);
    } else if (Level(context->kind) > 0) {
      message = "missing right operand for '" + context->text + "'";
    } else {
      message = "missing operand for '" + context->text + "'";
    }
    Error(t.offset, t.length, message);
    return Formula::False();
  }

  std::string_view text_;
  const ParseOptions& options_;
  std::vector<Token> tokens_;
  std::size_t pos_ = 0;
  const int max_depth_;
  int depth_ = 0;
  bool too_deep_ = false;
  std::vector<Diagnostic> diagnostics_;
  std::vector<ParseResult::ApOccurrence> aps_;
  mutable std::vector<std::size_t> line_starts_;
};

}  // namespace

std::vector<Lexeme> Lex(std::string_view text) {
  std::vector<Lexeme> tokens;
  std::vector<LexError> errors;
  LexText(text, tokens, errors);
  return tokens;
}

ParseResult Parse(std::string_view text, const ParseOptions& options) {
  return Parser(text, options).Run();
}

ParseLinesResult ParseLines(std::string_view text, std::string_view source_name) {
  ParseLinesResult out;
  std::size_t begin = 0;
  int line = 1;
  while (begin <= text.size()) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string_view::npos) end = text.size();
    std::string_view raw = text.substr(begin, end - begin);
    // A CRLF file's '\r' is not part of the line (columns after it would be one off).
    if (!raw.empty() && raw.back() == '\r') raw.remove_suffix(1);
    std::size_t first = 0;
    while (first < raw.size() && (raw[first] == ' ' || raw[first] == '\t' || raw[first] == '\r')) {
      ++first;
    }
    if (first < raw.size() && raw[first] != '#') {
      ParseOptions options;
      options.source_name = std::string(source_name);
      options.first_line = line;
      options.first_column = static_cast<int>(first) + 1;
      ParseResult r = Parse(raw.substr(first), options);
      for (Diagnostic& d : r.diagnostics) out.diagnostics.push_back(std::move(d));
      if (r.ok()) {
        out.formulas.push_back(std::move(r.formula));
        out.lines.push_back(line);
      }
    }
    if (end == text.size()) break;
    begin = end + 1;
    ++line;
  }
  return out;
}

Formula ParseOrThrow(std::string_view text) {
  ParseResult r = Parse(text);
  if (!r.ok()) throw std::invalid_argument(Render(r.diagnostics, r.input));
  return std::move(r.formula);
}

}  // namespace rtlplan::logic
