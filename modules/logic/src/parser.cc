#include "rtlplan/logic/parser.h"

#include <algorithm>
#include <cctype>
#include <stdexcept>
#include <utility>

namespace rtlplan::logic {
namespace {

enum class Tok {
  kEnd,
  kLParen,
  kRParen,
  kTrue,
  kFalse,
  kAp,
  kNot,
  kX,
  kF,
  kG,
  kAnd,
  kOr,
  kImplies,
  kEquiv,
  kXor,
  kU,
  kR,
  kW,
  kM,
};

struct Token {
  Tok kind = Tok::kEnd;
  std::size_t offset = 0;  // byte offset in the text
  std::size_t length = 0;  // bytes
  std::string text;        // the proposition's name for kAp; the spelling otherwise
};

bool IsIdentStart(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool IsIdentChar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.';
}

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

class Parser {
 public:
  Parser(std::string_view text, const ParseOptions& options) : text_(text), options_(options) {}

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

  SourceLocation Where(std::size_t offset) const {
    SourceLocation loc = LocationOf(text_, offset);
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

  void Push(Tok kind, std::size_t offset, std::size_t length, std::string text) {
    tokens_.push_back(Token{kind, offset, length, std::move(text)});
  }

  // Classifies an identifier (possibly the tail of a split F/G/X prefix).
  void PushWord(std::string_view word, std::size_t offset) {
    static const std::pair<std::string_view, Tok> kKeywords[] = {
        {"true", Tok::kTrue}, {"false", Tok::kFalse}, {"xor", Tok::kXor}, {"U", Tok::kU},
        {"R", Tok::kR},       {"V", Tok::kR},         {"W", Tok::kW},     {"M", Tok::kM},
    };
    for (const auto& [k, tok] : kKeywords) {
      if (word == k) return Push(tok, offset, word.size(), std::string(word));
    }
    // Leading F, G, X letters are operators applied to the rest ("GFa" = G F a).
    std::size_t ops = 0;
    while (ops < word.size() && (word[ops] == 'F' || word[ops] == 'G' || word[ops] == 'X')) ++ops;
    if (ops > 0) {
      for (std::size_t i = 0; i < ops; ++i) {
        const Tok t = word[i] == 'F' ? Tok::kF : word[i] == 'G' ? Tok::kG : Tok::kX;
        Push(t, offset + i, 1, std::string(1, word[i]));
      }
      if (ops < word.size()) {
        const std::string_view rest = word.substr(ops);
        if (std::isdigit(static_cast<unsigned char>(rest[0]))) {
          PushNumber(rest, offset + ops);
        } else {
          PushWord(rest, offset + ops);
        }
      }
      return;
    }
    Push(Tok::kAp, offset, word.size(), std::string(word));
  }

  void PushNumber(std::string_view word, std::size_t offset) {
    if (word == "1") return Push(Tok::kTrue, offset, 1, "1");
    if (word == "0") return Push(Tok::kFalse, offset, 1, "0");
    Error(offset, word.size(),
          "'" + std::string(word) +
              "' is not a valid atomic proposition (a name starts with a letter or '_'); "
              "quote it as \"" +
              std::string(word) + "\"");
    Push(Tok::kAp, offset, word.size(), std::string(word));
  }

  void Lex() {
    std::size_t i = 0;
    const std::size_t n = text_.size();
    auto starts = [&](std::string_view s) { return text_.substr(i, s.size()) == s; };
    while (i < n) {
      const char c = text_[i];
      if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v') {
        ++i;
        continue;
      }
      // Longest spellings first.
      struct Spelling {
        std::string_view text;
        Tok tok;
      };
      static const Spelling kSpellings[] = {
          {"<-->", Tok::kEquiv},  {"<->", Tok::kEquiv},  {"<=>", Tok::kEquiv},
          {"-->", Tok::kImplies}, {"->", Tok::kImplies}, {"=>", Tok::kImplies},
          {"&&", Tok::kAnd},      {"/\\", Tok::kAnd},    {"||", Tok::kOr},
          {"\\/", Tok::kOr},      {"[]", Tok::kG},       {"<>", Tok::kF},
          {"&", Tok::kAnd},       {"|", Tok::kOr},       {"^", Tok::kXor},
          {"!", Tok::kNot},       {"~", Tok::kNot},      {"(", Tok::kLParen},
          {")", Tok::kRParen},
      };
      bool matched = false;
      for (const Spelling& s : kSpellings) {
        if (s.text[0] == c && starts(s.text)) {
          Push(s.tok, i, s.text.size(), std::string(s.text));
          i += s.text.size();
          matched = true;
          break;
        }
      }
      if (matched) continue;
      if (IsIdentStart(c)) {
        std::size_t j = i + 1;
        while (j < n && IsIdentChar(text_[j])) ++j;
        PushWord(text_.substr(i, j - i), i);
        i = j;
        continue;
      }
      if (std::isdigit(static_cast<unsigned char>(c))) {
        std::size_t j = i + 1;
        while (j < n && IsIdentChar(text_[j])) ++j;
        PushNumber(text_.substr(i, j - i), i);
        i = j;
        continue;
      }
      if (c == '"') {
        LexQuoted(i);
        continue;
      }
      // Nothing valid starts here: say what was probably meant, then skip the byte.
      std::string message;
      if (starts("<=")) {
        Error(i, 2, "unexpected '<='; did you mean '<=>' or '->'?");
        i += 2;
        continue;
      }
      if (c == '=') {
        message = "unexpected '='; did you mean '->' or '<->'?";
      } else if (c == '-') {
        message = "unexpected '-'; did you mean '->'?";
      } else if (c == '<') {
        message = "unexpected '<'; did you mean '<->' or '<>'?";
      } else if (c == '{' || c == '}' || c == '[' || c == ']' || c == ';' || c == ':' || c == '*') {
        message = std::string("unexpected '") + c +
                  "' (SERE and PSL operators are not supported; use LTL)";
      } else if (static_cast<unsigned char>(c) >= 0x80) {
        message = "unexpected non-ASCII character; quote propositions with such names";
      } else if (std::isprint(static_cast<unsigned char>(c))) {
        message = std::string("unexpected character '") + c + "'";
      } else {
        message = "unexpected control character (byte " +
                  std::to_string(static_cast<unsigned char>(c)) + ")";
      }
      std::size_t len = 1;
      if (static_cast<unsigned char>(c) >= 0x80) {
        while (i + len < n && (static_cast<unsigned char>(text_[i + len]) & 0xC0) == 0x80) ++len;
      }
      Error(i, len, message);
      i += len;
    }
    Push(Tok::kEnd, n, 0, "");
  }

  void LexQuoted(std::size_t& i) {
    const std::size_t open = i;
    std::string name;
    ++i;
    while (i < text_.size() && text_[i] != '"') {
      if (text_[i] == '\\' && i + 1 < text_.size() &&
          (text_[i + 1] == '"' || text_[i + 1] == '\\')) {
        ++i;
      }
      name += text_[i];
      ++i;
    }
    if (i >= text_.size()) {
      Error(open, 1, "unterminated quoted atomic proposition (missing closing '\"')");
    } else {
      ++i;  // closing quote
    }
    if (name.empty()) {
      Error(open, i - open, "empty atomic proposition name \"\"");
      name = "\"\"";
    }
    Push(Tok::kAp, open, i - open, std::move(name));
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
    if (depth_ <= options_.max_depth) return false;
    if (!too_deep_) {
      Error(offset, 1,
            "formula nested too deeply (more than " + std::to_string(options_.max_depth) +
                " levels)");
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
          Formula right = ParseBinary(RightAssociative(op.kind) ? level : level + 1, &op);
          left = Formula::Make(BinaryOp(op.kind), {std::move(left), std::move(right)});
        }
        if (static_cast<int>(left.depth()) > options_.max_depth + 1) {
          depth_ = options_.max_depth + 1;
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
        aps_.push_back({t.text, Where(t.offset), static_cast<int>(t.length)});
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
  int depth_ = 0;
  bool too_deep_ = false;
  std::vector<Diagnostic> diagnostics_;
  std::vector<ParseResult::ApOccurrence> aps_;
};

}  // namespace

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
    const std::string_view raw = text.substr(begin, end - begin);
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
