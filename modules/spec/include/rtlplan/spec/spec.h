#pragma once
/// @file
/// Reactive Temporal Logic specs (paper §III): which propositions are
/// observations (uncontrollable) and which are behaviours (controllable, bound by
/// name to a nominal motion or an STL reach task), and the LTL formula.
///
/// The YAML form:
///
///     task: hot pan                       # a name
///     uncontrollable:                     # observations, with a description
///       hot: the pan is hot
///     controllable:                       # behaviours, each bound to something
///       stir: {motion: stir}              # a nominal (DS) motion, by name
///       press: {reach: button, epsilon: 0.02, speed: 0.2}   # F[0,t*] |x - target| <= eps
///     formula: G(hot -> stir) & G(!hot -> F press)
///     fallback: hold                      # or a behaviour's name; default hold
///     assume:                             # optional: what the environment guarantees
///       - G !(hot & cold)                 # an invariant over observations
///       - G(hot & !stir -> X hot)         # a transition constraint (X over observations)
///
/// A reach task names its target (a position the world provides) or gives it as
/// `[x, y, z]` in metres, its ε (m), and either `speed` v_u (m/s, t* = |x(0) - x*| / v_u)
/// or `deadline` t* (s). Full pose: `orientation: [w, x, y, z]` (unit within 1e-3,
/// normalised) with `angle_tolerance` θ_ε in (0, π] rad (default 0.1; only with an
/// orientation): then the tool must also be within θ_ε of that orientation, and t* from
/// the speed covers the turn too (docs/full-pose.md). The one-behaviour-at-a-time
/// constraint is added by the loader (`Spec::full_formula`), not written by the user.
///
/// Assumptions are safety constraints on the observations: a conjunct without G
/// holds on the first letter; G(φ) with φ over observations holds on every letter;
/// G(ψ) where ψ reads observations and behaviours now and observations next (X,
/// applied to observations only) relates each letter to the next. Anything else
/// (F, U, nested X, a behaviour under X, a G(...) that constrains only the robot)
/// is refused with its place.
///
/// Every problem in the file comes as a Diagnostic with line and column (YAML
/// syntax, a key given twice, unknown keys, a proposition of the formula that is
/// not declared, a name declared twice, a behaviour bound to nothing, a number that
/// is not finite or out of range); nothing throws. Numbers: ε in (0, 10] m, speed
/// in (0, 10] m/s, deadline in (0, 3600] s, target coordinates within ±100 m.
///
/// Allocates: yes.  Throws: only std::bad_alloc.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rtlplan/core/math.h"
#include "rtlplan/core/result.h"
#include "rtlplan/logic/formula.h"
#include "rtlplan/yaml/yaml.h"

namespace rtlplan::spec {

/// STL reach task F[0,t*] ‖x − x*‖ ≤ ε.
struct ReachTask {
  std::string target;                   ///< named target, resolved by the world
  std::optional<Vec3> target_position;  ///< or a fixed position, m
  double epsilon = 0.05;                ///< ε, m
  double speed = 0.2;                   ///< v_u, m/s (used when deadline == 0)
  double deadline = 0.0;                ///< t*, s; 0: from speed
  /// Full pose: also reach this orientation (unit, w first) within angle_tolerance.
  std::optional<Quat> orientation;
  double angle_tolerance = 0.1;  ///< θ_ε, rad
  /// Points passed through in order on the way (within ε of each), under the same t*
  /// (each leg's share of it in proportion to its length); at most kMaxVia.
  std::vector<Vec3> via;
  static constexpr std::size_t kMaxVia = 16;
};

/// A nominal motion, a reach task, or the built-in hold: stay at the pose where it was
/// chosen (the safety barriers active; `NAME: hold` in a spec).
enum class BehaviourKind { kMotion, kReach, kHold };

struct Behaviour {
  std::string name;  ///< the controllable proposition
  BehaviourKind kind = BehaviourKind::kMotion;
  std::string motion;    ///< kMotion: the nominal motion's name
  ReachTask reach;       ///< kReach
  SourceLocation where;  ///< its declaration
  bool durative() const noexcept { return kind == BehaviourKind::kReach; }
};

struct Observation {
  std::string name;         ///< the uncontrollable proposition
  std::string description;  ///< for people and the dashboard
  SourceLocation where;
};

/// How an environment assumption constrains the schedule of observations (see
/// task/analysis.h): on the first letter only, on every letter, or between a letter
/// (its observations and behaviour) and the next letter's observations (X).
enum class AssumptionKind { kInitial, kInvariant, kTransition };

/// One conjunct of the spec's `assume:` section.
struct Assumption {
  std::string text;        ///< the conjunct, Spot syntax
  logic::Formula formula;  ///< G(ψ) for invariants and transition constraints; φ otherwise
  AssumptionKind kind = AssumptionKind::kInvariant;
  SourceLocation where;
};

struct Spec {
  std::string source;                     ///< file name
  std::string task;                       ///< the task's name
  std::vector<Observation> observations;  ///< σu, in declaration order
  std::vector<Behaviour> behaviours;      ///< in declaration order
  std::string formula_text;               ///< as written
  SourceLocation formula_where;           ///< where the formula starts in the file
  logic::Formula formula;                 ///< as written
  logic::Formula full_formula;            ///< with the one-behaviour-at-a-time conjunct
  int fallback = -1;                      ///< behaviour index on deadlock; -1: hold still
  std::vector<Assumption> assumptions;    ///< what the environment guarantees (`assume:`)

  /// Every proposition: behaviours first, then observations (the automaton's order).
  std::vector<std::string> Propositions() const;
  int BehaviourIndex(std::string_view name) const noexcept;
  int ObservationIndex(std::string_view name) const noexcept;
};

/// Loads a spec from YAML text, with the `spec:` overrides among `overrides` applied.
Result<Spec> LoadSpec(std::string_view yaml, std::string_view source_name = "<spec>",
                      const std::vector<yaml::YamlOverride>& overrides = {});

/// Reads and loads a spec file (a missing file is a diagnostic too).
Result<Spec> LoadSpecFile(const std::string& path,
                          const std::vector<yaml::YamlOverride>& overrides = {});

/// Whether each top-level conjunct lies in the paper's grammar (6):
/// Ψ ::= ψ | G(φ ⇒ Ψ) | G(ψ ⇒ Ψ) | Ψ ∧ Ψ, with ψ over behaviours only and φ over
/// observations only. Outside the fragment is a warning, not a refusal.
struct GrammarReport {
  struct Conjunct {
    std::string text;  ///< the conjunct, Spot syntax
    bool in_fragment = false;
    std::string reason;  ///< why not, when not
  };
  std::vector<Conjunct> conjuncts;
  /// The assumptions, each with its kind ("initial condition", "invariant",
  /// "transition constraint"); the loader has refused any it cannot use.
  struct AssumptionEntry {
    std::string text;
    std::string kind;
  };
  std::vector<AssumptionEntry> assumptions;
  bool all_in_fragment() const noexcept;
};
GrammarReport CheckGrammar(const Spec& spec);

}  // namespace rtlplan::spec

namespace rtlplan::spec {

/// A timeline of observation changes for discrete replays (`rtlplan plan`):
///
///     rate: 200                 # planner ticks per second (default 200)
///     duration: 6               # seconds (default: 1 s after the last event)
///     reach_time: {press: 0.5}  # seconds a reach behaviour takes (default 1)
///     events:
///       - {t: 0, hot: true}     # observations that change at t (others keep their value)
///       - {t: 2.5, hot: false}
///
/// Bounds: rate in [0.001, 10000] ticks/s, times and durations in [0, 86400] s,
/// at most 10,000,000 ticks in all. Events are listed in time order (an event before an
/// earlier-listed one is an error at its `t`, not sorted into place) and none comes after
/// the `duration` when one is given.
struct Timeline {
  static constexpr double kMaxRate = 10000.0;
  static constexpr double kMaxDuration = 86400.0;
  static constexpr long long kMaxTicks = 10000000;
  double rate = 200.0;
  double duration = 0.0;
  std::vector<double> reach_time;  ///< per behaviour, s
  struct Event {
    double t = 0.0;
    std::vector<std::pair<int, bool>> set;  ///< (observation index, value)
  };
  std::vector<Event> events;  ///< in time order, as listed
};

/// Loads a timeline for `spec` (observation and behaviour names are checked).
Result<Timeline> LoadTimeline(std::string_view yaml, const Spec& spec,
                              std::string_view source_name = "<events>");

}  // namespace rtlplan::spec
