#include "rtlplan/spec/spec.h"

#include "rtlplan/core/suggest.h"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <set>
#include <sstream>

#include "rtlplan/logic/parser.h"
#include "rtlplan/logic/printer.h"
#include "rtlplan/yaml/yaml.h"

namespace rtlplan::spec {
namespace {

class Loader {
 public:
  Loader(std::string_view text, std::string_view source,
         const std::vector<yaml::YamlOverride>& overrides)
      : y_(text, source) {
    spec_.source = std::string(source);
    y_.SetOverrides(overrides, yaml::YamlOverride::File::kSpec);
  }

  Result<Spec> Run() {
    const std::optional<YAML::Node> loaded = y_.Load();
    if (!loaded) return Result<Spec>::Failure(y_.TakeDiagnostics());
    const YAML::Node& root = *loaded;
    if (!root.IsMap()) {
      y_.Error(root.Mark(),
               "a spec is a YAML mapping with task, uncontrollable, controllable and formula");
      return Result<Spec>::Failure(y_.TakeDiagnostics());
    }
    YAML::Node formula_node, assume_node;
    std::string fallback;
    YAML::Mark fallback_mark;
    for (const auto& kv : root) {
      const std::string key = y_.Key(kv.first);
      if (key == "task") {
        spec_.task = y_.String(kv.second, "task").value_or("");
      } else if (key == "uncontrollable") {
        ReadObservations(kv.second);
      } else if (key == "controllable") {
        ReadBehaviours(kv.second);
      } else if (key == "formula") {
        formula_node = kv.second;
      } else if (key == "assume") {
        assume_node = kv.second;
      } else if (key == "fallback") {
        fallback = y_.Name(kv.second, "fallback").value_or("");
        fallback_mark = kv.second.Mark();
      }
    }
    y_.CheckKeys(root, {"task", "uncontrollable", "controllable", "formula", "assume", "fallback"},
                 "the spec", Severity::kWarning);
    if (spec_.behaviours.empty())
      y_.Error(root.Mark(), "no controllable proposition (behaviour) declared");
    if (!formula_node) {
      y_.Error(root.Mark(), "missing 'formula'");
    } else {
      ReadFormula(formula_node);
    }
    if (assume_node) ReadAssumptions(assume_node);
    if (!fallback.empty() && fallback != "hold") {
      spec_.fallback = spec_.BehaviourIndex(fallback);
      if (spec_.fallback < 0) {
        y_.Error(fallback_mark, "fallback '" + fallback +
                                    "' is not a declared behaviour (or 'hold')" +
                                    DidYouMean(fallback, [&] {
                                      std::vector<std::string> names{"hold"};
                                      for (const auto& b : spec_.behaviours)
                                        names.push_back(b.name);
                                      return names;
                                    }()));
      }
    }
    if (y_.has_errors()) return Result<Spec>::Failure(y_.TakeDiagnostics());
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
    return Result<Spec>(std::move(spec_), y_.TakeDiagnostics());
  }

 private:
  // A name must be a proposition the LTL lexer reads back as one atom.
  bool CheckName(const std::string& name, const YAML::Mark& m) {
    if (name.empty()) {
      y_.Error(m, "empty proposition name");
      return false;
    }
    if (name.size() > 128) {
      y_.Error(m, "a proposition name has at most 128 bytes");
      return false;
    }
    if (declared_.count(name)) {
      y_.Error(m, "'" + name + "' is declared twice");
      return false;
    }
    declared_.insert(name);
    if (logic::QuoteApName(name) != name) {
      y_.Warning(m, "'" + name + "' must be written " + logic::QuoteApName(name) +
                        " in the formula (Spot's syntax would not read it as one name)");
    }
    return true;
  }

  void ReadObservations(const YAML::Node& n) {
    if (!n.IsMap()) {
      if (!n.IsNull())
        y_.Error(n.Mark(), "'uncontrollable' maps each observation to a description");
      return;
    }
    for (const auto& kv : n) {
      const std::string name = y_.Key(kv.first);
      if (!CheckName(name, kv.first.Mark())) continue;
      Observation o;
      o.name = name;
      o.where = y_.Where(kv.first.Mark());
      if (kv.second.IsScalar()) {
        o.description = kv.second.Scalar();
      } else if (kv.second.IsMap() && kv.second["description"]) {
        y_.CheckKeys(kv.second, {"description"}, "observation '" + name + "'");
        o.description = y_.String(kv.second["description"], "description").value_or("");
      } else if (!kv.second.IsNull()) {
        y_.Error(kv.second.Mark(), "an observation's value is its description");
      }
      spec_.observations.push_back(std::move(o));
    }
  }

  void ReadBehaviours(const YAML::Node& n) {
    if (!n.IsMap()) {
      y_.Error(n.Mark(),
               "'controllable' maps each behaviour to {motion: NAME}, {reach: TARGET, ...} or "
               "hold");
      return;
    }
    for (const auto& kv : n) {
      const std::string name = y_.Key(kv.first);
      if (!CheckName(name, kv.first.Mark())) continue;
      if (name == "hold") {  // the fallback's word and the logs' name for holding still
        y_.Error(kv.first.Mark(),
                 "'hold' names holding still (the fallback, the logs): call the behaviour "
                 "otherwise, e.g. wait: hold");
        continue;
      }
      Behaviour b;
      b.name = name;
      b.where = y_.Where(kv.first.Mark());
      const YAML::Node& v = kv.second;
      if (v.IsScalar() && v.Scalar() == "hold") {  // the built-in: stay where chosen
        b.kind = BehaviourKind::kHold;
        spec_.behaviours.push_back(std::move(b));
        continue;
      }
      if (!v.IsMap() || (!v["motion"] && !v["reach"])) {
        y_.Error(v.IsNull() ? kv.first.Mark() : v.Mark(),
                 "behaviour '" + name +
                     "' is bound to nothing: give {motion: NAME}, {reach: TARGET} or hold");
        continue;
      }
      if (v["motion"] && v["reach"]) {
        y_.Error(v.Mark(), "behaviour '" + name + "' is bound to both a motion and a reach task");
        continue;
      }
      if (v["motion"]) {
        y_.CheckKeys(v, {"motion", "description"}, "behaviour '" + name + "'", Severity::kWarning);
        b.kind = BehaviourKind::kMotion;
        b.motion = y_.Name(v["motion"], "motion").value_or("");
      } else {
        y_.CheckKeys(v,
                     {"reach", "epsilon", "speed", "deadline", "orientation", "angle_tolerance",
                      "via", "description"},
                     "behaviour '" + name + "'", Severity::kWarning);
        b.kind = BehaviourKind::kReach;
        const YAML::Node& t = v["reach"];
        if (t.IsSequence()) {
          const auto p = y_.Numbers(t, "reach", 3, -100.0, 100.0);
          if (p) b.reach.target_position = Vec3((*p)[0], (*p)[1], (*p)[2]);
        } else if (t.IsScalar()) {
          b.reach.target = y_.Name(t, "reach").value_or("");
        } else {
          y_.Error(t.Mark(), "'reach' is a target's name or a position [x, y, z] in metres");
        }
        if (v["epsilon"]) b.reach.epsilon = Positive(v["epsilon"], "epsilon", 10.0, 0.05);
        if (v["speed"] && v["deadline"]) {
          y_.Error(v["deadline"].Mark(), "give either 'speed' or 'deadline', not both");
        }
        if (v["speed"]) b.reach.speed = Positive(v["speed"], "speed", 10.0, 0.2);
        if (v["deadline"]) b.reach.deadline = Positive(v["deadline"], "deadline", 3600.0, 0.0);
        if (v["orientation"]) {
          const auto q = y_.Numbers(v["orientation"], "orientation", 4, -1.0, 1.0);
          if (q) {
            const Quat o((*q)[0], (*q)[1], (*q)[2], (*q)[3]);
            if (std::abs(o.norm() - 1.0) > 1e-3) {
              y_.Error(v["orientation"].Mark(),
                       "'orientation' is a unit quaternion [w, x, y, z] (its norm is " +
                           std::to_string(o.norm()) + ")");
            } else {
              b.reach.orientation = o.normalized();
            }
          }
        }
        if (const YAML::Node& via = v["via"]) {
          if (!via.IsSequence() || via.size() == 0 || via.size() > ReachTask::kMaxVia) {
            y_.Error(via.Mark(), "'via' is a list of 1 to " + std::to_string(ReachTask::kMaxVia) +
                                     " points [x, y, z] in metres, passed in order");
          } else {
            for (std::size_t i = 0; i < via.size(); ++i) {
              const auto p = y_.Numbers(via[i], "a via point", 3, -100.0, 100.0);
              if (p) b.reach.via.emplace_back((*p)[0], (*p)[1], (*p)[2]);
            }
          }
        }
        if (v["angle_tolerance"]) {
          if (!v["orientation"]) {
            y_.Error(v["angle_tolerance"].Mark(), "'angle_tolerance' needs an 'orientation'");
          }
          b.reach.angle_tolerance = Positive(v["angle_tolerance"], "angle_tolerance", 3.14159, 0.1);
        }
      }
      spec_.behaviours.push_back(std::move(b));
    }
  }

  // A number in (0, hi]; `otherwise` (after an error) when it is not.
  double Positive(const YAML::Node& n, const char* what, double hi, double otherwise) {
    const std::optional<double> v = y_.Number(n, what, 0.0, hi);
    if (v && *v <= 0) {
      y_.Error(n.Mark(), std::string("'") + what + "' must be positive (got " + n.Scalar() + ")");
      return otherwise;
    }
    return v.value_or(otherwise);
  }

  // Parses a formula written as a YAML scalar, with diagnostics placed in the file.
  std::optional<logic::ParseResult> ParseScalar(const YAML::Node& n, const char* what) {
    if (!n.IsScalar()) {
      y_.Error(n.Mark(), std::string("'") + what + "' must be LTL text");
      return std::nullopt;
    }
    const yaml::YamlReader::LocatedText located = y_.Located(n);
    logic::ParseOptions o;
    o.source_name = y_.source();
    o.source_map = &located.map;
    logic::ParseResult r = logic::Parse(located.text, o);
    for (Diagnostic& d : r.diagnostics) y_.diagnostics().push_back(std::move(d));
    if (!r.ok()) return std::nullopt;
    return r;
  }

  // Every proposition of a formula must be declared.
  void CheckDeclared(const logic::ParseResult& r) {
    std::set<std::string> reported;
    for (const auto& occ : r.aps) {
      if (declared_.count(occ.name) || reported.count(occ.name)) continue;
      reported.insert(occ.name);
      y_.Add(occ.location, Severity::kError,
             "proposition '" + occ.name +
                 "' is not declared (add it under 'controllable' or 'uncontrollable')" +
                 DidYouMean(occ.name, std::vector<std::string>(declared_.begin(), declared_.end())),
             occ.length);
    }
  }

  void ReadFormula(const YAML::Node& n) {
    std::optional<logic::ParseResult> r = ParseScalar(n, "formula");
    if (!r) return;
    spec_.formula_text = n.Scalar();
    spec_.formula_where = y_.Where(n.Mark());
    spec_.formula = r->formula;
    CheckDeclared(*r);
    // Declared but unused: a warning.
    for (const std::string& name : declared_) {
      bool used = false;
      for (const auto& occ : r->aps) used = used || occ.name == name;
      if (!used) {
        y_.Warning(n.Mark(), "proposition '" + name + "' is declared but not used in the formula");
      }
    }
  }

  // assume: a formula or a list of them; each top-level conjunct is one assumption.
  void ReadAssumptions(const YAML::Node& n) {
    std::vector<YAML::Node> items;
    if (n.IsSequence()) {
      for (const auto& k : n) items.push_back(k);
    } else if (n.IsScalar()) {
      items.push_back(n);
    } else if (!n.IsNull()) {
      y_.Error(n.Mark(), "'assume' is a formula or a list of formulas over the observations");
      return;
    }
    for (const YAML::Node& item : items) {
      std::optional<logic::ParseResult> r = ParseScalar(item, "assume");
      if (!r) continue;
      CheckDeclared(*r);
      const SourceLocation where = y_.Where(item.Mark());
      std::vector<logic::Formula> parts;
      if (r->formula.op() == logic::Op::kAnd) {
        parts = r->formula.children();
      } else {
        parts.push_back(r->formula);
      }
      for (const logic::Formula& part : parts) {
        Assumption a;
        a.text = logic::ToString(part);
        a.formula = part;
        a.where = where;
        std::string why;
        if (!ClassifyAssumption(part, a.kind, why)) {
          y_.Add(where, Severity::kError, "assumption '" + a.text + "': " + why);
          continue;
        }
        spec_.assumptions.push_back(std::move(a));
      }
    }
  }

  // Which observations and behaviours a Boolean-with-X formula reads now and next;
  // false (and why) when it uses another temporal operator or X twice.
  bool Reads(const logic::Formula& f, bool next, bool& obs_now, bool& beh_now, bool& obs_next,
             std::string& why) {
    using logic::Op;
    switch (f.op()) {
      case Op::kTrue:
      case Op::kFalse:
        return true;
      case Op::kAp:
        if (spec_.ObservationIndex(f.ap_name()) >= 0) {
          (next ? obs_next : obs_now) = true;
          return true;
        }
        if (spec_.BehaviourIndex(f.ap_name()) >= 0) {
          if (next) {
            why = "'X " + f.ap_name() +
                  "' reads the robot's next behaviour; an assumption constrains the environment";
            return false;
          }
          beh_now = true;
        }
        return true;
      case Op::kX:
        if (next) {
          why =
              "X inside X is not supported (transition constraints relate one letter to the next)";
          return false;
        }
        return Reads(f.child(0), true, obs_now, beh_now, obs_next, why);
      case Op::kNot:
      case Op::kAnd:
      case Op::kOr:
      case Op::kImplies:
      case Op::kEquiv:
      case Op::kXor:
        for (const logic::Formula& k : f.children()) {
          if (!Reads(k, next, obs_now, beh_now, obs_next, why)) return false;
        }
        return true;
      default:
        why = "'" + std::string(logic::OpName(f.op())) +
              "' is not supported: assumptions are safety constraints (G of a Boolean formula, "
              "with X over observations)";
        return false;
    }
  }

  bool ClassifyAssumption(const logic::Formula& f, AssumptionKind& kind, std::string& why) {
    const bool always = f.op() == logic::Op::kG;
    const logic::Formula& body = always ? f.child(0) : f;
    bool obs_now = false, beh_now = false, obs_next = false;
    if (!Reads(body, false, obs_now, beh_now, obs_next, why)) return false;
    if (!obs_now && !obs_next) {
      why = "it reads no observation; an assumption says what the environment does";
      return false;
    }
    if (beh_now && !obs_next) {
      why = "without X it would constrain the robot's behaviour, not the environment";
      return false;
    }
    kind = !always    ? AssumptionKind::kInitial
           : obs_next ? AssumptionKind::kTransition
                      : AssumptionKind::kInvariant;
    return true;
  }

  yaml::YamlReader y_;
  Spec spec_;
  std::set<std::string> declared_;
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

Result<Spec> LoadSpec(std::string_view yaml, std::string_view source_name,
                      const std::vector<yaml::YamlOverride>& overrides) {
  return Loader(yaml, source_name, overrides).Run();
}

Result<Spec> LoadSpecFile(const std::string& path,
                          const std::vector<yaml::YamlOverride>& overrides) {
  std::string text;
  std::vector<Diagnostic> diags;
  if (!yaml::ReadTextFile(path, text, diags)) return Result<Spec>::Failure(std::move(diags));
  return LoadSpec(text, path, overrides);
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
  for (const Assumption& a : spec.assumptions) {
    r.assumptions.push_back({a.text, a.kind == AssumptionKind::kInitial ? "initial condition"
                                     : a.kind == AssumptionKind::kInvariant
                                         ? "invariant"
                                         : "transition constraint"});
  }
  return r;
}

}  // namespace rtlplan::spec
