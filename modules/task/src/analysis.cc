#include "rtlplan/task/analysis.h"

#include <algorithm>
#include <deque>
#include <map>
#include <stdexcept>
#include <tuple>

namespace rtlplan::task {
namespace {

logic::Letter LetterOf(const PlannerConfig& c, Valuation v, int behaviour) {
  logic::Letter l = 0;
  for (std::size_t i = 0; i < c.uncontrollable.size(); ++i) {
    if ((v >> i) & 1) l |= logic::Letter{1} << c.uncontrollable[i];
  }
  if (behaviour >= 0) l |= logic::Letter{1} << c.controllable[behaviour];
  return l;
}

}  // namespace

PlannerConfig PlannerConfigFromSpec(const spec::Spec& s,
                                    const automata::TranslateOptions& options) {
  PlannerConfig c;
  const std::vector<std::string> aps = s.Propositions();
  c.automaton = automata::Translate(s.full_formula, options, aps);
  for (const spec::Behaviour& b : s.behaviours) {
    c.controllable.push_back(c.automaton.ap_index(b.name));
    c.durative.push_back(b.durative());
  }
  for (const spec::Observation& o : s.observations) {
    c.uncontrollable.push_back(c.automaton.ap_index(o.name));
  }
  c.fallback = s.fallback;
  return c;
}

DeadlockReport AnalyzeDeadlocks(const Planner& p) {
  DeadlockReport r;
  const PlannerConfig& c = p.config();
  const std::uint32_t n = p.num_states();
  const std::size_t k = c.uncontrollable.size();
  if (k > 12) throw std::invalid_argument("AnalyzeDeadlocks: at most 12 observations");
  const Valuation values = Valuation{1} << k;

  // Automaton states reachable under any σu and any behaviour.
  std::vector<char> reach(n, 0);
  std::vector<std::uint32_t> stack{c.automaton.initial()};
  reach[c.automaton.initial()] = 1;
  while (!stack.empty()) {
    const std::uint32_t q = stack.back();
    stack.pop_back();
    for (std::uint32_t e = 0; e < c.automaton.out(q).size(); ++e) {
      const std::uint32_t w = c.automaton.out(q)[e].dst;
      if (reach[w]) continue;
      for (Valuation v = 0; v < values; ++v) {
        if (p.EdgeOptions(v, q, e) != 0) {
          reach[w] = 1;
          stack.push_back(w);
          break;
        }
      }
    }
  }
  for (std::uint32_t q = 0; q < n; ++q) r.reachable_states += reach[q];
  for (Valuation v = 0; v < values; ++v) {
    DeadlockReport::PerValuation pv;
    pv.sigma_u = v;
    for (std::uint32_t q = 0; q < n; ++q) {
      if (!reach[q]) continue;
      (p.DistanceToTarget(v, q) == UINT32_MAX ? pv.dead : pv.live).push_back(q);
    }
    r.per_valuation.push_back(std::move(pv));
  }

  // Breadth-first over the planner's configurations (state, σu, running behaviour).
  struct Config {
    std::uint32_t state;
    Valuation sigma_u;
    int behaviour;
    bool operator<(const Config& o) const {
      return std::tie(state, sigma_u, behaviour) < std::tie(o.state, o.sigma_u, o.behaviour);
    }
  };
  std::map<Config, std::int64_t> parent_index;
  std::vector<Config> order;
  std::vector<std::int64_t> parent;
  std::deque<std::size_t> queue;
  for (Valuation v = 0; v < values; ++v) {
    const Config start{c.automaton.initial(), v, -1};
    parent_index.emplace(start, static_cast<std::int64_t>(order.size()));
    order.push_back(start);
    parent.push_back(-1);
    queue.push_back(order.size() - 1);
  }
  while (!queue.empty()) {
    const std::size_t i = queue.front();
    queue.pop_front();
    const Config cfg = order[i];
    const Planner::Choice choice = p.Choose(cfg.sigma_u, cfg.state, cfg.behaviour);
    if (choice.behaviour < 0) {
      r.deadlock_free = false;
      for (std::int64_t j = static_cast<std::int64_t>(i); j >= 0; j = parent[j]) {
        r.witness.push_back({order[j].sigma_u, order[j].behaviour, order[j].state});
      }
      std::reverse(r.witness.begin(), r.witness.end());
      break;
    }
    for (Valuation v = 0; v < values; ++v) {
      const Config next{choice.next_state, v, choice.behaviour};
      if (parent_index.count(next)) continue;
      parent_index.emplace(next, static_cast<std::int64_t>(order.size()));
      order.push_back(next);
      parent.push_back(static_cast<std::int64_t>(i));
      queue.push_back(order.size() - 1);
    }
  }
  r.configurations = order.size();
  return r;
}

TraceMonitor::TraceMonitor(const PlannerConfig& config)
    : config_(config), current_(config.automaton.num_states(), 0) {
  current_[config.automaton.initial()] = 1;
}

void TraceMonitor::Step(Valuation sigma_u, int behaviour) {
  const logic::Letter l = LetterOf(config_, sigma_u, behaviour);
  letters_.push_back(l);
  std::vector<char> next(current_.size(), 0);
  bool any = false;
  for (std::uint32_t q = 0; q < current_.size(); ++q) {
    if (!current_[q]) continue;
    for (const automata::Edge& e : config_.automaton.out(q)) {
      if (automata::Matches(e.label, l)) {
        next[e.dst] = 1;
        any = true;
      }
    }
  }
  current_ = std::move(next);
  empty_ = !any;
}

std::vector<std::uint32_t> TraceMonitor::states() const {
  std::vector<std::uint32_t> out;
  for (std::uint32_t q = 0; q < current_.size(); ++q) {
    if (current_[q]) out.push_back(q);
  }
  return out;
}

bool TraceMonitor::LassoAccepted(std::size_t loop_start) const {
  if (loop_start >= letters_.size()) {
    throw std::invalid_argument("TraceMonitor::LassoAccepted: the cycle would be empty");
  }
  logic::LassoWord w;
  w.aps = config_.automaton.aps();
  w.prefix.assign(letters_.begin(), letters_.begin() + static_cast<std::ptrdiff_t>(loop_start));
  w.cycle.assign(letters_.begin() + static_cast<std::ptrdiff_t>(loop_start), letters_.end());
  return automata::Accepts(config_.automaton, w);
}

}  // namespace rtlplan::task
