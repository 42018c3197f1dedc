// `rtlplan check SPEC` (static analysis) and `rtlplan plan SPEC --events FILE`
// (discrete replay with the planner in the loop).
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <memory>
#include <sstream>

#include "commands.h"
#include "inputs.h"
#include "rtlplan/logic/printer.h"
#include "rtlplan/task/analysis.h"

namespace rtlplan::cli {
namespace {

struct SpecCliOptions {
  std::string spec;
  std::string events;
  bool json = false;
};

// Loads and reports a spec; nullopt (diagnostics printed) on errors.
std::optional<spec::Spec> Load(const std::string& path, Streams& s) {
  std::string text;
  if (!ReadFileText(path, s, text)) return std::nullopt;
  Result<spec::Spec> r = spec::LoadSpec(text, path);
  s.err << Render(r.diagnostics(), text);
  if (!r.ok()) return std::nullopt;
  return r.value();
}

std::string Valuation(const spec::Spec& sp, task::Valuation v) {
  std::string out;
  for (std::size_t i = 0; i < sp.observations.size(); ++i) {
    if (!out.empty()) out += ' ';
    out += sp.observations[i].name + "=" + (((v >> i) & 1) ? "1" : "0");
  }
  return out.empty() ? "(no observations)" : out;
}

std::string BehaviourName(const spec::Spec& sp, int b) {
  return b < 0 ? std::string("hold") : sp.behaviours[b].name;
}

int RunCheck(const SpecCliOptions& o, Streams& s) {
  const std::optional<spec::Spec> sp = Load(o.spec, s);
  if (!sp) return 2;
  task::Planner planner(task::PlannerConfigFromSpec(*sp));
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
  if (sp->observations.size() > 12) {
    s.out << "deadlock analysis: skipped (more than 12 observations)\n";
    return 0;
  }
  const task::DeadlockReport r = task::AnalyzeDeadlocks(planner);
  s.out << "reachable automaton states: " << r.reachable_states << "\n";
  for (const auto& pv : r.per_valuation) {
    s.out << "  " << Valuation(*sp, pv.sigma_u) << ": " << pv.live.size()
          << " with an accepting lasso";
    if (!pv.dead.empty()) {
      s.out << ", " << pv.dead.size() << " without {";
      for (std::size_t i = 0; i < pv.dead.size(); ++i) s.out << (i ? " " : "") << pv.dead[i];
      s.out << "}";
    }
    s.out << "\n";
  }
  if (r.deadlock_free) {
    s.out << "remark (§IV-A): holds: after every change of the observations an accepting lasso "
             "remains along the planner's plans ("
          << r.configurations << " configurations explored)\n";
    return 0;
  }
  s.out << "remark (§IV-A): FAILS: a deadlock is reachable; shortest witness:\n";
  for (std::size_t i = 0; i < r.witness.size(); ++i) {
    const task::WitnessStep& w = r.witness[i];
    s.out << "  step " << i << ": " << Valuation(*sp, w.sigma_u) << ", state " << w.state;
    if (i + 1 < r.witness.size()) {
      s.out << ", planner runs " << BehaviourName(*sp, r.witness[i + 1].behaviour);
    } else {
      s.out << ": no accepting lasso; the planner falls back to "
            << BehaviourName(*sp, sp->fallback);
    }
    s.out << "\n";
  }
  return 1;
}

const char* StatusName(task::PlanStatus st) {
  switch (st) {
    case task::PlanStatus::kOk:
      return "ok";
    case task::PlanStatus::kHolding:
      return "holding";
    case task::PlanStatus::kDeadlock:
      return "deadlock";
    case task::PlanStatus::kRejected:
      return "violated";
  }
  return "?";
}

int RunPlan(const SpecCliOptions& o, Streams& s) {
  const std::optional<spec::Spec> sp = Load(o.spec, s);
  if (!sp) return 2;
  std::string text;
  if (!ReadFileText(o.events, s, text)) return 2;
  Result<spec::Timeline> tl = spec::LoadTimeline(text, *sp, o.events);
  s.err << Render(tl.diagnostics(), text);
  if (!tl.ok()) return 2;
  const spec::Timeline& t = tl.value();
  task::Planner planner(task::PlannerConfigFromSpec(*sp));
  task::TraceMonitor monitor(planner.config());
  const long ticks = static_cast<long>(std::llround(t.duration * t.rate));
  task::Valuation sigma = 0;
  std::size_t next_event = 0;
  int last_behaviour = -2;
  task::PlanStatus last_status = task::PlanStatus::kOk;
  task::Valuation last_sigma = ~task::Valuation{0};
  double started = 0.0;  // when the running behaviour started
  int exit_code = 0;
  for (long k = 0; k <= ticks; ++k) {
    const double now = static_cast<double>(k) / t.rate;
    while (next_event < t.events.size() && t.events[next_event].t <= now + 1e-9) {
      for (const auto& [obs, value] : t.events[next_event].set) {
        sigma =
            value ? (sigma | (task::Valuation{1} << obs)) : (sigma & ~(task::Valuation{1} << obs));
      }
      ++next_event;
    }
    // A reach behaviour completes after its reach time.
    const bool complete = last_behaviour < 0 || !sp->behaviours[last_behaviour].durative() ||
                          now - started >= t.reach_time[last_behaviour] - 1e-9;
    const task::Decision d = planner.Tick(sigma, complete);
    if (d.status != task::PlanStatus::kHolding && last_behaviour >= -1 && k > 0) {
      monitor.Step(last_sigma, last_behaviour);
    }
    if (d.behaviour != last_behaviour || d.status != last_status || sigma != last_sigma) {
      if (d.behaviour != last_behaviour) started = now;
      const task::Explanation x = planner.Explain();
      if (o.json) {
        nlohmann::json j;
        j["t"] = now;
        j["tick"] = k;
        nlohmann::json obs;
        for (std::size_t i = 0; i < sp->observations.size(); ++i) {
          obs[sp->observations[i].name] = ((sigma >> i) & 1) != 0;
        }
        j["observations"] = obs;
        j["behaviour"] = BehaviourName(*sp, d.behaviour);
        j["status"] = StatusName(d.status);
        j["state"] = d.state;
        j["state_set"] = x.state_set;
        j["plan"] = x.plan;
        j["reason"] = x.reason;
        s.out << j.dump() << "\n";
      } else {
        s.out << "t=" << std::fixed << std::setprecision(3) << now << "  " << Valuation(*sp, sigma)
              << "  -> " << BehaviourName(*sp, d.behaviour) << " [" << StatusName(d.status)
              << "]  states {";
        for (std::size_t i = 0; i < x.state_set.size(); ++i)
          s.out << (i ? " " : "") << x.state_set[i];
        s.out << "}  " << x.reason << "\n";
      }
    }
    if (d.status == task::PlanStatus::kRejected || d.status == task::PlanStatus::kDeadlock) {
      exit_code = 1;
    }
    last_behaviour = d.behaviour;
    last_status = d.status;
    last_sigma = sigma;
  }
  if (!o.json) {
    s.out << (monitor.violated()
                  ? "verdict: the run violates the spec\n"
                  : "verdict: no violation in " + std::to_string(ticks + 1) + " ticks\n");
  }
  return monitor.violated() ? 1 : exit_code;
}

}  // namespace

void AddSpecCommands(CLI::App& app, Runner& runner) {
  auto o = std::make_shared<SpecCliOptions>();
  CLI::App* check = app.add_subcommand(
      "check", "check a spec: automaton size, grammar (6), deadlocks (the paper's Remark)");
  check->add_option("spec", o->spec, "the spec (YAML)")->required();
  check->callback([o, &runner] { runner = [o](Streams& s) { return RunCheck(*o, s); }; });

  CLI::App* plan = app.add_subcommand("plan", "replay a timeline of observations with the planner");
  plan->add_option("spec", o->spec, "the spec (YAML)")->required();
  plan->add_option("-e,--events", o->events, "the timeline (YAML)")->required();
  plan->add_flag("--json", o->json, "one JSON object per decision");
  plan->callback([o, &runner] { runner = [o](Streams& s) { return RunPlan(*o, s); }; });
}

}  // namespace rtlplan::cli
