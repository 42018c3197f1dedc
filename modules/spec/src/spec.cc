#include "rtlplan/spec/spec.h"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <set>
#include <sstream>

#include "rtlplan/logic/parser.h"
#include "rtlplan/logic/printer.h"

namespace rtlplan::spec {
namespace {

class Loader {
 public:
  Loader(std::string_view text, std::string_view source) : text_(text), source_(source) {
    spec_.source = std::string(source);
  }

  Result<Spec> Run() {
    YAML::Node root;
    try {
      root = YAML::Load(std::string(text_));
    } catch (const YAML::Exception& e) {
      Error(e.mark, "YAML syntax: " + e.msg);
      return Result<Spec>::Failure(std::move(diags_));
    }
    if (!root.IsMap()) {
      Error(root.Mark(),
            "a spec is a YAML mapping with task, uncontrollable, controllable and "
            "formula");
      return Result<Spec>::Failure(std::move(diags_));
    }
    YAML::Node formula_node;
    std::string fallback;
    YAML::Mark fallback_mark;
    for (const auto& kv : root) {
      const std::string key = kv.first.as<std::string>("");
      if (key == "task") {
        spec_.task = Scalar(kv.second, "task");
      } else if (key == "uncontrollable") {
        ReadObservations(kv.second);
      } else if (key == "controllable") {
        ReadBehaviours(kv.second);
      } else if (key == "formula") {
        formula_node = kv.second;
      } else if (key == "fallback") {
        fallback = Scalar(kv.second, "fallback");
        fallback_mark = kv.second.Mark();
      } else {
        Warning(kv.first.Mark(), "unknown key '" + key +
                                     "' (expected task, uncontrollable, controllable, formula, "
                                     "fallback)");
      }
    }
    if (spec_.behaviours.empty())
      Error(root.Mark(), "no controllable proposition (behaviour) declared");
    if (!formula_node) {
      Error(root.Mark(), "missing 'formula'");
    } else {
      ReadFormula(formula_node);
    }
    if (!fallback.empty() && fallback != "hold") {
      spec_.fallback = spec_.BehaviourIndex(fallback);
      if (spec_.fallback < 0) {
        Error(fallback_mark, "fallback '" + fallback + "' is not a declared behaviour (or 'hold')");
      }
    }
    if (HasErrors(diags_)) return Result<Spec>::Failure(std::move(diags_));
    // The one-behaviour-at-a-time constraint: G(exactly one behaviour).
    std::vector<logic::Formula> choices;
    for (std::size_t b = 0; b < spec_.behaviours.size(); ++b) {
      std::vector<logic::Formula> lits;
      for (std::size_t c = 0; c < spec_.behaviours.size(); ++c) {
        const logic::Formula ap = logic::Formula::Ap(spec_.behaviours[c].name);
        lits.push_back(b == c ? ap : logic::Formula::Not(ap));
      }
      choices.push_back(logic::Formula::And(lits));
    }
    spec_.full_formula =
        logic::Formula::And(spec_.formula, logic::Formula::G(logic::Formula::Or(choices)));
    return Result<Spec>(std::move(spec_), std::move(diags_));
  }

 private:
  SourceLocation Where(const YAML::Mark& m) const {
    if (m.line < 0) return {};
    return {m.line + 1, m.column + 1};
  }
  void Add(const YAML::Mark& m, Severity s, std::string message) {
    Diagnostic d;
    d.source = std::string(source_);
    d.location = Where(m);
    d.severity = s;
    d.message = std::move(message);
    diags_.push_back(std::move(d));
  }
  void Error(const YAML::Mark& m, std::string message) {
    Add(m, Severity::kError, std::move(message));
  }
  void Warning(const YAML::Mark& m, std::string message) {
    Add(m, Severity::kWarning, std::move(message));
  }

  std::string Scalar(const YAML::Node& n, const std::string& what) {
    if (!n.IsScalar()) {
      Error(n.Mark(), "'" + what + "' must be a single value");
      return {};
    }
    return n.as<std::string>();
  }

  std::optional<double> Number(const YAML::Node& n, const std::string& what, bool positive) {
    double v = 0;
    try {
      if (!n.IsScalar()) throw YAML::Exception(n.Mark(), "");
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      Error(n.Mark(), "'" + what + "' must be a number");
      return std::nullopt;
    }
    if (positive && !(v > 0)) {
      Error(n.Mark(), "'" + what + "' must be positive (got " + n.as<std::string>() + ")");
      return std::nullopt;
    }
    return v;
  }

  // A name must be a proposition the LTL lexer reads back as one atom.
  bool CheckName(const std::string& name, const YAML::Mark& m) {
    if (name.empty()) {
      Error(m, "empty proposition name");
      return false;
    }
    if (declared_.count(name)) {
      Error(m, "'" + name + "' is declared twice");
      return false;
    }
    declared_.insert(name);
    if (logic::QuoteApName(name) != name) {
      Warning(m, "'" + name + "' must be written " + logic::QuoteApName(name) +
                     " in the formula (it is not a plain identifier, or starts with F, G or X)");
    }
    return true;
  }

  void ReadObservations(const YAML::Node& n) {
    if (!n.IsMap()) {
      if (!n.IsNull()) Error(n.Mark(), "'uncontrollable' maps each observation to a description");
      return;
    }
    for (const auto& kv : n) {
      const std::string name = kv.first.as<std::string>("");
      if (!CheckName(name, kv.first.Mark())) continue;
      Observation o;
      o.name = name;
      o.where = Where(kv.first.Mark());
      if (kv.second.IsScalar()) {
        o.description = kv.second.as<std::string>();
      } else if (kv.second.IsMap() && kv.second["description"]) {
        o.description = Scalar(kv.second["description"], "description");
      } else if (!kv.second.IsNull()) {
        Error(kv.second.Mark(), "an observation's value is its description");
      }
      spec_.observations.push_back(std::move(o));
    }
  }

  void ReadBehaviours(const YAML::Node& n) {
    if (!n.IsMap()) {
      Error(n.Mark(),
            "'controllable' maps each behaviour to {motion: NAME} or {reach: TARGET, ...}");
      return;
    }
    for (const auto& kv : n) {
      const std::string name = kv.first.as<std::string>("");
      if (!CheckName(name, kv.first.Mark())) continue;
      Behaviour b;
      b.name = name;
      b.where = Where(kv.first.Mark());
      const YAML::Node& v = kv.second;
      if (!v.IsMap() || (!v["motion"] && !v["reach"])) {
        Error(
            v.IsNull() ? kv.first.Mark() : v.Mark(),
            "behaviour '" + name + "' is bound to nothing: give {motion: NAME} or {reach: TARGET}");
        continue;
      }
      if (v["motion"] && v["reach"]) {
        Error(v.Mark(), "behaviour '" + name + "' is bound to both a motion and a reach task");
        continue;
      }
      for (const auto& field : v) {
        const std::string f = field.first.as<std::string>("");
        static const std::set<std::string> known = {"motion", "reach",    "epsilon",
                                                    "speed",  "deadline", "description"};
        if (!known.count(f))
          Warning(field.first.Mark(), "unknown key '" + f + "' in behaviour '" + name + "'");
      }
      if (v["motion"]) {
        b.kind = BehaviourKind::kMotion;
        b.motion = Scalar(v["motion"], "motion");
      } else {
        b.kind = BehaviourKind::kReach;
        const YAML::Node& t = v["reach"];
        if (t.IsSequence() && t.size() == 3) {
          Vec3 p;
          for (int i = 0; i < 3; ++i) {
            const std::optional<double> c = Number(t[i], "reach", false);
            p[i] = c.value_or(0.0);
          }
          b.reach.target_position = p;
        } else if (t.IsScalar()) {
          b.reach.target = t.as<std::string>();
        } else {
          Error(t.Mark(), "'reach' is a target's name or a position [x, y, z] in metres");
        }
        if (v["epsilon"]) b.reach.epsilon = Number(v["epsilon"], "epsilon", true).value_or(0.05);
        if (v["speed"] && v["deadline"]) {
          Error(v["deadline"].Mark(), "give either 'speed' or 'deadline', not both");
        }
        if (v["speed"]) b.reach.speed = Number(v["speed"], "speed", true).value_or(0.2);
        if (v["deadline"]) b.reach.deadline = Number(v["deadline"], "deadline", true).value_or(0.0);
      }
      spec_.behaviours.push_back(std::move(b));
    }
  }

  // Parses the formula from the raw file text, so that diagnostics point into the file.
  void ReadFormula(const YAML::Node& n) {
    if (!n.IsScalar()) {
      Error(n.Mark(), "'formula' must be LTL text");
      return;
    }
    const std::string value = n.as<std::string>();
    spec_.formula_text = value;
    const YAML::Mark m = n.Mark();
    logic::ParseOptions o;
    o.source_name = std::string(source_);
    std::string text = value;
    if (m.pos >= 0 && static_cast<std::size_t>(m.pos) < text_.size()) {
      const char c = text_[m.pos];
      if (c == '|' || c == '>') {
        // Block scalar: the raw lines after the indicator, indentation and all.
        const std::size_t start = text_.find('\n', m.pos);
        if (start != std::string_view::npos) {
          std::size_t end = start + 1;
          std::size_t indent = 0;
          while (start + 1 + indent < text_.size() && text_[start + 1 + indent] == ' ') ++indent;
          // Lines more indented than the key belong to the scalar.
          while (end < text_.size()) {
            std::size_t nl = text_.find('\n', end);
            if (nl == std::string_view::npos) nl = text_.size();
            const std::string_view line = text_.substr(end, nl - end);
            std::size_t lead = 0;
            while (lead < line.size() && line[lead] == ' ') ++lead;
            if (lead < indent && lead < line.size()) break;
            end = nl + 1;
          }
          text = std::string(text_.substr(start + 1, std::min(end, text_.size()) - start - 1));
          o.first_line = m.line + 2;
          o.first_column = 1;
        }
      } else if (c == '"' || c == '\'') {
        o.first_line = m.line + 1;
        o.first_column = m.column + 2;
      } else {
        o.first_line = m.line + 1;
        o.first_column = m.column + 1;
      }
    }
    logic::ParseResult r = logic::Parse(text, o);
    for (Diagnostic& d : r.diagnostics) diags_.push_back(std::move(d));
    if (!r.ok()) return;
    spec_.formula = r.formula;
    // Every proposition of the formula must be declared.
    std::set<std::string> reported;
    for (const auto& occ : r.aps) {
      if (declared_.count(occ.name) || reported.count(occ.name)) continue;
      reported.insert(occ.name);
      Diagnostic d;
      d.source = std::string(source_);
      d.location = occ.location;
      d.length = occ.length;
      d.message = "proposition '" + occ.name +
                  "' is not declared (add it under 'controllable' or 'uncontrollable')";
      diags_.push_back(std::move(d));
    }
    // Declared but unused: a warning.
    for (const std::string& name : declared_) {
      bool used = false;
      for (const auto& occ : r.aps) used = used || occ.name == name;
      if (!used) {
        Diagnostic d;
        d.source = std::string(source_);
        d.location = Where(m);
        d.severity = Severity::kWarning;
        d.message = "proposition '" + name + "' is declared but not used in the formula";
        diags_.push_back(std::move(d));
      }
    }
  }

  std::string_view text_, source_;
  Spec spec_;
  std::set<std::string> declared_;
  std::vector<Diagnostic> diags_;
};

// Which kinds of propositions a formula mentions.
void Kinds(const logic::Formula& f, const Spec& s, bool& beh, bool& obs) {
  for (const std::string& ap : logic::AtomicPropositions(f)) {
    if (s.BehaviourIndex(ap) >= 0) beh = true;
    if (s.ObservationIndex(ap) >= 0) obs = true;
  }
}

// Ψ ::= ψ | G(φ -> Ψ) | G(ψ -> Ψ) | Ψ & Ψ.
bool InFragment(const logic::Formula& f, const Spec& s, std::string& why) {
  using logic::Op;
  bool beh = false, obs = false;
  Kinds(f, s, beh, obs);
  if (!obs) return true;  // ψ: over behaviours only
  if (f.op() == Op::kAnd) {
    for (const logic::Formula& k : f.children()) {
      if (!InFragment(k, s, why)) return false;
    }
    return true;
  }
  if (f.op() == Op::kG && f.child(0).op() == Op::kImplies) {
    const logic::Formula& lhs = f.child(0).child(0);
    bool lb = false, lo = false;
    Kinds(lhs, s, lb, lo);
    if (lb && lo) {
      why = "the condition of '" + logic::ToString(f) + "' mixes observations and behaviours";
      return false;
    }
    return InFragment(f.child(0).child(1), s, why);
  }
  if (f.op() == Op::kG && f.child(0).op() == Op::kAnd) {
    for (const logic::Formula& k : f.child(0).children()) {
      if (!InFragment(logic::Formula::G(k), s, why)) return false;
    }
    return true;
  }
  why = "'" + logic::ToString(f) +
        "' mentions observations outside a G(condition -> ...) of grammar (6)";
  return false;
}

}  // namespace

std::vector<std::string> Spec::Propositions() const {
  std::vector<std::string> out;
  for (const Behaviour& b : behaviours) out.push_back(b.name);
  for (const Observation& o : observations) out.push_back(o.name);
  return out;
}

int Spec::BehaviourIndex(std::string_view name) const noexcept {
  for (std::size_t i = 0; i < behaviours.size(); ++i) {
    if (behaviours[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

int Spec::ObservationIndex(std::string_view name) const noexcept {
  for (std::size_t i = 0; i < observations.size(); ++i) {
    if (observations[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

Result<Spec> LoadSpec(std::string_view yaml, std::string_view source_name) {
  return Loader(yaml, source_name).Run();
}

Result<Spec> LoadSpecFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    Diagnostic d;
    d.source = path;
    d.message = "cannot open the spec file";
    return Result<Spec>::Failure({d});
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  return LoadSpec(ss.str(), path);
}

bool GrammarReport::all_in_fragment() const noexcept {
  for (const Conjunct& c : conjuncts) {
    if (!c.in_fragment) return false;
  }
  return true;
}

GrammarReport CheckGrammar(const Spec& spec) {
  GrammarReport r;
  std::vector<logic::Formula> parts;
  if (spec.formula.op() == logic::Op::kAnd) {
    parts = spec.formula.children();
  } else {
    parts.push_back(spec.formula);
  }
  for (const logic::Formula& p : parts) {
    GrammarReport::Conjunct c;
    c.text = logic::ToString(p);
    c.in_fragment = InFragment(p, spec, c.reason);
    r.conjuncts.push_back(std::move(c));
  }
  return r;
}

}  // namespace rtlplan::spec
