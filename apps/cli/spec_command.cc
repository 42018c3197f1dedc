// `rtlplan check SPEC` (static analysis) and `rtlplan plan SPEC --events FILE`
// (discrete replay with the planner in the loop). The work is in the task module
// (AnalyzeDeadlocks, Replay); this file reads the inputs and prints.
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <memory>
#include <sstream>

#include "commands.h"
#include "inputs.h"
#include "rtlplan/core/file.h"
#include "rtlplan/logic/printer.h"
#include "rtlplan/task/analysis.h"
#include "rtlplan/task/replay.h"
#include "rtlplan/yaml/yaml.h"

namespace rtlplan::cli {
namespace {

struct SpecCliOptions {
  std::string spec;
  std::string events;
  std::string witness;
  bool json = false;
  bool verbose = false;
  automata::TranslateOptions translate;  ///< --max-states, --max-work
};

// Loads and reports a spec; nullopt (diagnostics printed) on errors.
std::optional<spec::Spec> Load(const std::string& path, Streams& s) {
  std::string text;
  std::vector<Diagnostic> diags;
  if (!yaml::ReadTextFile(path, text, diags)) {
    s.err << Render(diags, "");
    return std::nullopt;
  }
  Result<spec::Spec> r = spec::LoadSpec(text, path);
  s.err << Render(r.diagnostics(), text);
  if (!r.ok()) return std::nullopt;
  return r.value();
}

// σu as "name=0 name=1 ..."; observations outside `shown` print as '*'.
std::string Valuation(const spec::Spec& sp, task::Valuation v,
                      task::Valuation shown = ~task::Valuation{0}) {
  std::string out;
  for (std::size_t i = 0; i < sp.observations.size(); ++i) {
    if (!out.empty()) out += ' ';
    out += sp.observations[i].name + "=" +
           (((shown >> i) & 1) == 0 ? "*"
            : ((v >> i) & 1)        ? "1"
                                    : "0");
  }
  return out.empty() ? "(no observations)" : out;
}

std::string BehaviourName(const spec::Spec& sp, int b) {
  return b < 0 ? std::string("hold") : sp.behaviours[b].name;
}

std::string States(const std::vector<std::uint32_t>& states) {
  std::string out = "{";
  for (std::size_t i = 0; i < states.size(); ++i) out += (i ? " " : "") + std::to_string(states[i]);
  return out + "}";
}

// The witness as a timeline `rtlplan plan` replays tick by tick: every observation
// set at every tick, reaches complete at once (reach_time 0).
std::string WitnessTimeline(const spec::Spec& sp, const task::DeadlockReport& r,
                            const std::string& spec_path) {
  std::ostringstream y;
  y << "# A deadlock witness of " << spec_path << " (rtlplan check --witness).\n"
    << "# Replay: rtlplan plan " << spec_path << " --events THIS_FILE\n"
    << "rate: 200\n"
    << "duration: " << static_cast<double>(r.witness.size()) / 200.0 << "\n";
  bool any_reach = false;
  for (const spec::Behaviour& b : sp.behaviours) any_reach = any_reach || b.durative();
  if (any_reach) {
    y << "reach_time: {";
    bool first = true;
    for (const spec::Behaviour& b : sp.behaviours) {
      if (!b.durative()) continue;
      y << (first ? "" : ", ") << logic::QuoteApName(b.name) << ": 0";
      first = false;
    }
    y << "}\n";
  }
  y << "events:\n";
  for (std::size_t i = 0; i < r.witness.size(); ++i) {
    y << "  - {t: " << static_cast<double>(i) / 200.0;
    for (std::size_t o = 0; o < sp.observations.size(); ++o) {
      y << ", " << sp.observations[o].name << ": "
        << (((r.witness[i].sigma_u >> o) & 1) ? "true" : "false");
    }
    y << "}\n";
  }
  return y.str();
}

int RunCheck(const SpecCliOptions& o, Streams& s) {
  const std::optional<spec::Spec> sp = Load(o.spec, s);
  if (!sp) return 2;
  Result<task::PlannerConfig> config = task::BuildPlannerConfig(*sp, o.translate);
  s.err << RenderFromFiles(config.diagnostics());
  if (!config.ok()) return 2;
  task::Planner planner(std::move(config).value());
  const task::Assumptions assumptions(*sp);
  const automata::Automaton& a = planner.config().automaton;
  s.out << "spec " << o.spec << " (task \"" << sp->task << "\"): " << sp->behaviours.size()
        << " behaviours, " << sp->observations.size() << " observations\n";
  s.out << "automaton: " << a.num_states() << " states, " << a.num_edges()
        << " edges, state-based Büchi" << (a.IsDeterministic() ? ", deterministic" : "") << "\n";
  const spec::GrammarReport g = spec::CheckGrammar(*sp);
  s.out << "grammar (6): " << g.conjuncts.size() << " conjunct(s), "
        << (g.all_in_fragment() ? "all in the fragment the paper's guarantees cover"
                                : "some outside the fragment (warning)")
        << "\n";
  for (const auto& c : g.conjuncts) {
    s.out << "  " << (c.in_fragment ? "ok   " : "warn ") << c.text;
    if (!c.in_fragment) s.out << "\n       " << c.reason;
    s.out << "\n";
  }
  if (!g.assumptions.empty()) {
    s.out << "assumptions: " << g.assumptions.size()
          << " (the analysis considers only the schedules that satisfy them)\n";
    for (const auto& e : g.assumptions) {
      s.out << "  " << std::left << std::setw(22) << e.kind << std::right << e.text << "\n";
    }
  }
  const task::DeadlockReport r = task::AnalyzeDeadlocks(planner, assumptions);
  using V = task::DeadlockReport::Verdict;
  if (r.verdict == V::kUnsatisfiable) {
    s.out << "remark (§IV-A): FAILS: the spec is unsatisfiable: no run at all satisfies it\n";
    return 1;
  }
  if (r.verdict == V::kTooLarge) {
    s.out << "remark (§IV-A): not analysed: " << r.message << "\n";
    s.err << "rtlplan check: error: the deadlock analysis did not run (" << r.message << ")\n";
    return 2;
  }
  int relevant = 0;
  for (std::size_t i = 0; i < sp->observations.size(); ++i) relevant += (r.relevant >> i) & 1;
  s.out << "reachable automaton states: " << r.reachable_states << "\n";
  std::size_t possible = 0, all_live = 0;
  for (const auto& pv : r.per_valuation) {
    if (!pv.possible) continue;
    ++possible;
    all_live += pv.dead.empty();
  }
  s.out << "valuations of the " << relevant
        << " observation(s) that matter: " << r.per_valuation.size();
  if (!assumptions.empty()) s.out << ", " << possible << " possible under the assumptions";
  s.out << "; under " << all_live << " every reachable state keeps an accepting lasso, under "
        << possible - all_live << " some do not"
        << (o.verbose || possible == all_live ? "" : " (--verbose lists them)") << "\n";
  if (o.verbose) {
    for (const auto& pv : r.per_valuation) {
      s.out << "  " << Valuation(*sp, pv.sigma_u, r.relevant) << ": ";
      if (!pv.possible) {
        s.out << "impossible under the assumptions\n";
        continue;
      }
      s.out << pv.live.size() << " with an accepting lasso";
      if (!pv.dead.empty()) s.out << ", " << pv.dead.size() << " without " << States(pv.dead);
      s.out << "\n";
    }
  }
  if (r.verdict == V::kHolds) {
    s.out << "remark (§IV-A): holds: no schedule of observations"
          << (assumptions.empty() ? "" : " allowed by the assumptions")
          << " leads the planner into a deadlock (" << r.configurations
          << " planner run states explored)\n";
    return 0;
  }
  s.out << "remark (§IV-A): FAILS: a deadlock is reachable; shortest witness, tick by tick:\n";
  for (std::size_t i = 0; i < r.witness.size(); ++i) {
    const task::WitnessStep& w = r.witness[i];
    s.out << "  tick " << i << ": " << Valuation(*sp, w.sigma_u, r.relevant);
    if (i + 1 < r.witness.size()) {
      s.out << " -> " << BehaviourName(*sp, w.behaviour) << ", state " << w.state << "\n";
    } else {
      s.out << " -> no accepting lasso from the planner's states; it falls back to "
            << BehaviourName(*sp, sp->fallback) << "\n";
    }
  }
  if (!o.witness.empty()) {
    std::string error;
    if (!WriteFileChecked(o.witness, WitnessTimeline(*sp, r, o.spec), error)) {
      s.err << "rtlplan check: error: " << error << " (the witness)\n";
      return 2;
    }
    s.out << "witness timeline: " << o.witness << " (replay it with rtlplan plan)\n";
  }
  return 1;
}

int RunPlan(const SpecCliOptions& o, Streams& s) {
  const std::optional<spec::Spec> sp = Load(o.spec, s);
  if (!sp) return 2;
  std::string text;
  std::vector<Diagnostic> diags;
  if (!yaml::ReadTextFile(o.events, text, diags)) {
    s.err << Render(diags, "");
    return 2;
  }
  Result<spec::Timeline> tl = spec::LoadTimeline(text, *sp, o.events);
  s.err << Render(tl.diagnostics(), text);
  if (!tl.ok()) return 2;
  Result<task::PlannerConfig> config = task::BuildPlannerConfig(*sp);
  s.err << RenderFromFiles(config.diagnostics());
  if (!config.ok()) return 2;
  task::Planner planner(std::move(config).value());
  const task::Assumptions assumptions(*sp);
  const task::ReplayResult r =
      task::Replay(planner, tl.value(), assumptions, [&](const task::ReplayEvent& e) {
        const task::Explanation x = planner.Explain();
        const task::Decision& d = e.decision;
        if (o.json) {
          nlohmann::json j;
          j["t"] = e.t;
          j["tick"] = e.tick;
          nlohmann::json obs = nlohmann::json::object();
          for (std::size_t i = 0; i < sp->observations.size(); ++i) {
            obs[sp->observations[i].name] = ((e.sigma_u >> i) & 1) != 0;
          }
          j["observations"] = obs;
          j["behaviour"] = BehaviourName(*sp, d.behaviour);
          j["status"] = task::PlanStatusName(d.status);
          j["state"] = d.state;
          j["state_set"] = x.state_set;
          j["plan"] = x.plan;
          j["plan_loop_start"] = x.plan_loop_start;
          j["cube"] = x.edge_label;
          j["reason"] = x.reason;
          s.out << j.dump() << "\n";
        } else {
          s.out << "t=" << std::fixed << std::setprecision(3) << e.t << "  "
                << Valuation(*sp, e.sigma_u) << "  -> " << BehaviourName(*sp, d.behaviour) << " ["
                << task::PlanStatusName(d.status) << "]  states " << States(x.state_set) << "  "
                << x.reason << "\n";
        }
      });
  std::ostringstream verdict;
  if (r.word.violated) {
    verdict << "verdict: the run violates the spec (letter " << r.word.violated_at + 1 << ")";
  } else {
    verdict << "verdict: no violation in " << r.ticks << " ticks (" << r.word.letters
            << " letters)";
    if (r.deadlock_ticks > 0) verdict << "; " << r.deadlock_ticks << " ticks in deadlock";
    if (r.word.deadlocked) {
      verdict << "; it ends in a deadlock: no continuation satisfies the spec";
    } else if (r.word.continuation) {
      verdict << "; continued as planned under the last observations, it satisfies the spec";
    } else {
      verdict << "; its continuation as planned is NOT accepted";
    }
  }
  if (r.assumption_broken_at >= 0) {
    verdict << "; the assumption " << r.assumption_broken << " broke at t=" << std::setprecision(3)
            << r.assumption_broken_at;
  }
  if (o.json) {
    nlohmann::json j;
    j["verdict"] = r.all_hold() ? "holds" : "fails";
    j["ticks"] = r.ticks;
    j["letters"] = r.word.letters;
    j["violated"] = r.word.violated;
    j["deadlock_ticks"] = r.deadlock_ticks;
    j["continuation_accepted"] = r.word.continuation;
    if (r.assumption_broken_at >= 0) j["assumption_broken"] = r.assumption_broken;
    s.out << j.dump() << "\n";
  } else {
    s.out << verdict.str() << "\n";
  }
  return r.all_hold() ? 0 : 1;
}

}  // namespace

void AddSpecCommands(CLI::App& app, Runner& runner) {
  auto o = std::make_shared<SpecCliOptions>();
  CLI::App* check = app.add_subcommand(
      "check", "check a spec: automaton size, grammar (6), deadlocks (the paper's Remark)");
  check->add_option("spec", o->spec, "the spec (YAML)")->required();
  check->add_flag("-v,--verbose", o->verbose, "list every valuation of the observations");
  check
      ->add_option("--witness", o->witness,
                   "write a deadlock witness here, as a timeline for rtlplan plan")
      ->check(OutputPath());
  check
      ->add_option("--max-states", o->translate.max_states,
                   "refuse a formula whose construction needs more states than this")
      ->capture_default_str()
      ->check(WholeIn(1, 10000000));
  AddMaxWork(check, o->translate.max_work, "the translation of the spec's formula");
  check->callback([o, &runner] { runner = [o](Streams& s) { return RunCheck(*o, s); }; });

  CLI::App* plan = app.add_subcommand("plan", "replay a timeline of observations with the planner");
  plan->add_option("spec", o->spec, "the spec (YAML)")->required();
  plan->add_option("-e,--events", o->events, "the timeline (YAML)")->required();
  plan->add_flag("--json", o->json, "one JSON object per decision, then the verdict");
  plan->callback([o, &runner] { runner = [o](Streams& s) { return RunPlan(*o, s); }; });
}

}  // namespace rtlplan::cli
