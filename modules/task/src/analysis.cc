#include "rtlplan/task/analysis.h"

#include <algorithm>
#include <map>
#include <stdexcept>
#include <string_view>
#include <unordered_map>

#include "rtlplan/automata/product.h"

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

Result<PlannerConfig> BuildPlannerConfig(const spec::Spec& s,
                                         const automata::TranslateOptions& options) {
  try {
    return PlannerConfigFromSpec(s, options);
  } catch (const std::exception& e) {
    Diagnostic d;
    d.source = s.source;
    d.location = s.formula_where;
    d.message = std::string("the formula's automaton cannot be built: ") + e.what();
    return Result<PlannerConfig>::Failure({d});
  }
}

// --- Assumptions -------------------------------------------------------------

Assumptions::Assumptions(const spec::Spec& spec) {
  for (const spec::Assumption& a : spec.assumptions) {
    Conjunct c;
    c.text = a.text;
    c.initial = a.kind == spec::AssumptionKind::kInitial;
    const logic::Formula body = c.initial ? a.formula : a.formula.child(0);
    const std::size_t before = nodes_.size();
    c.root = Compile(body, spec, false);
    for (std::size_t i = before; i < nodes_.size(); ++i) {
      c.next = c.next || nodes_[i].kind == Node::Kind::kNextObs;
      c.behaviour = c.behaviour || nodes_[i].kind == Node::Kind::kBeh;
    }
    conjuncts_.push_back(std::move(c));
  }
}

std::uint32_t Assumptions::Compile(const logic::Formula& f, const spec::Spec& spec, bool next) {
  using logic::Op;
  Node node;
  switch (f.op()) {
    case Op::kTrue:
      node.kind = Node::Kind::kTrue;
      break;
    case Op::kFalse:
      node.kind = Node::Kind::kFalse;
      break;
    case Op::kAp: {
      const int o = spec.ObservationIndex(f.ap_name());
      const int b = spec.BehaviourIndex(f.ap_name());
      if (o >= 0) {
        node.kind = next ? Node::Kind::kNextObs : Node::Kind::kObs;
        node.index = o;
        observations_ |= Valuation{1} << o;
      } else if (b >= 0 && !next) {
        node.kind = Node::Kind::kBeh;
        node.index = b;
      } else {
        throw std::invalid_argument("Assumptions: '" + f.ap_name() +
                                    "' is not an observation of the spec here");
      }
      break;
    }
    case Op::kX:
      if (next) throw std::invalid_argument("Assumptions: X inside X is not supported");
      return Compile(f.child(0), spec, true);
    case Op::kNot:
    case Op::kAnd:
    case Op::kOr:
    case Op::kImplies:
    case Op::kEquiv:
    case Op::kXor: {
      node.kind = f.op() == Op::kNot       ? Node::Kind::kNot
                  : f.op() == Op::kAnd     ? Node::Kind::kAnd
                  : f.op() == Op::kOr      ? Node::Kind::kOr
                  : f.op() == Op::kImplies ? Node::Kind::kImplies
                  : f.op() == Op::kEquiv   ? Node::Kind::kEquiv
                                           : Node::Kind::kXor;
      for (const logic::Formula& k : f.children()) node.kids.push_back(Compile(k, spec, next));
      break;
    }
    default:
      throw std::invalid_argument("Assumptions: temporal operator '" +
                                  std::string(logic::OpName(f.op())) + "' is not supported");
  }
  nodes_.push_back(std::move(node));
  return static_cast<std::uint32_t>(nodes_.size() - 1);
}

bool Assumptions::Eval(std::uint32_t i, Valuation sigma, int behaviour,
                       Valuation next) const noexcept {
  const Node& n = nodes_[i];
  switch (n.kind) {
    case Node::Kind::kTrue:
      return true;
    case Node::Kind::kFalse:
      return false;
    case Node::Kind::kObs:
      return ((sigma >> n.index) & 1) != 0;
    case Node::Kind::kNextObs:
      return ((next >> n.index) & 1) != 0;
    case Node::Kind::kBeh:
      return behaviour == n.index;
    case Node::Kind::kNot:
      return !Eval(n.kids[0], sigma, behaviour, next);
    case Node::Kind::kAnd:
      for (const std::uint32_t k : n.kids) {
        if (!Eval(k, sigma, behaviour, next)) return false;
      }
      return true;
    case Node::Kind::kOr:
      for (const std::uint32_t k : n.kids) {
        if (Eval(k, sigma, behaviour, next)) return true;
      }
      return false;
    case Node::Kind::kImplies:
      return !Eval(n.kids[0], sigma, behaviour, next) || Eval(n.kids[1], sigma, behaviour, next);
    case Node::Kind::kEquiv:
      return Eval(n.kids[0], sigma, behaviour, next) == Eval(n.kids[1], sigma, behaviour, next);
    case Node::Kind::kXor:
      return Eval(n.kids[0], sigma, behaviour, next) != Eval(n.kids[1], sigma, behaviour, next);
  }
  return false;
}

const char* Assumptions::kind(std::size_t i) const noexcept {
  const Conjunct& c = conjuncts_[i];
  if (c.initial) return "initial condition";
  return c.next ? "transition constraint" : "invariant";
}

bool Assumptions::Allows(std::size_t position, Valuation sigma, int behaviour, Valuation next,
                         std::size_t* broken) const noexcept {
  for (std::size_t i = 0; i < conjuncts_.size(); ++i) {
    const Conjunct& c = conjuncts_[i];
    if (c.initial && position != 0) continue;
    if (!Eval(c.root, sigma, behaviour, next)) {
      if (broken) *broken = i;
      return false;
    }
  }
  return true;
}

bool Assumptions::Possible(Valuation sigma) const noexcept {
  for (const Conjunct& c : conjuncts_) {
    if (c.initial || c.next || c.behaviour) continue;
    if (!Eval(c.root, sigma, -1, 0)) return false;
  }
  return true;
}

bool Assumptions::PossibleFirst(Valuation sigma) const noexcept {
  if (!Possible(sigma)) return false;
  for (const Conjunct& c : conjuncts_) {
    if (!c.initial || c.next || c.behaviour) continue;
    if (!Eval(c.root, sigma, -1, 0)) return false;
  }
  return true;
}

// --- The deadlock analysis -------------------------------------------------------

namespace {

// A class of valuations the planner and the assumptions treat alike, explored
// through its members `rep` and, when it has more than one, `alt`.
struct AnalysisClass {
  Valuation rep = 0, alt = 0;
  std::uint64_t members = 0;
  bool possible = true;
};

// The key of a run state: what Step reads of it (every explored state is kOk).
std::string Key(const PlannerState& s, bool first) {
  std::string k;
  k.reserve(s.set.size() * 8 + 24);
  for (const std::uint64_t w : s.set) k.append(reinterpret_cast<const char*>(&w), 8);
  k.append(reinterpret_cast<const char*>(&s.sigma_u), 8);
  k.append(reinterpret_cast<const char*>(&s.behaviour), 4);
  k.append(reinterpret_cast<const char*>(&s.committed), 4);
  k.append(reinterpret_cast<const char*>(&s.last.edge), 4);
  k.push_back(first ? 1 : 0);
  return k;
}

}  // namespace

DeadlockReport AnalyzeDeadlocks(const Planner& p, const Assumptions& assumptions,
                                const AnalysisOptions& options) {
  DeadlockReport r;
  const PlannerConfig& c = p.config();
  const std::uint32_t n = p.num_states();
  const std::size_t k = c.uncontrollable.size();
  const Valuation all = k == 0 ? 0 : (~Valuation{0} >> (64 - k));
  const Valuation relevant = p.relevant_observations() | (assumptions.observations() & all);
  r.relevant = relevant;
  std::vector<int> bits;
  for (std::size_t i = 0; i < k; ++i) {
    if ((relevant >> i) & 1) bits.push_back(static_cast<int>(i));
  }
  if (!p.has_classes() || bits.size() > static_cast<std::size_t>(kMaxClassObservations)) {
    r.verdict = DeadlockReport::Verdict::kTooLarge;
    r.message = std::to_string(bits.size()) +
                " observations matter to the automaton and the assumptions; the analysis "
                "enumerates their valuations and takes at most " +
                std::to_string(kMaxClassObservations);
    return r;
  }
  const std::size_t count = std::size_t{1} << bits.size();
  auto expand = [&](std::size_t i) {
    Valuation v = 0;
    for (std::size_t j = 0; j < bits.size(); ++j) {
      if ((i >> j) & 1) v |= Valuation{1} << bits[j];
    }
    return v;
  };

  // An unsatisfiable spec has no accepting run at all.
  if (automata::IsEmpty(c.automaton)) {
    r.verdict = DeadlockReport::Verdict::kUnsatisfiable;
    return r;
  }

  // Classes: the planner's class of σu and the observations the assumptions read.
  std::vector<AnalysisClass> classes;
  std::vector<std::uint32_t> class_of(count);
  {
    std::unordered_map<std::uint64_t, std::uint32_t> ids;
    for (std::size_t i = 0; i < count; ++i) {
      const Valuation v = expand(i);
      const std::uint64_t key =
          (static_cast<std::uint64_t>(p.ClassOf(v)) << 32) ^ (v & assumptions.observations());
      const auto [it, fresh] = ids.emplace(key, static_cast<std::uint32_t>(classes.size()));
      if (fresh) {
        AnalysisClass cl;
        cl.rep = v;
        cl.possible = assumptions.Possible(v);
        classes.push_back(cl);
      }
      AnalysisClass& cl = classes[it->second];
      if (cl.members == 1) cl.alt = v;
      ++cl.members;
      class_of[i] = it->second;
    }
  }
  auto index_of = [&](Valuation v) {
    std::size_t i = 0;
    for (std::size_t j = 0; j < bits.size(); ++j) i |= static_cast<std::size_t>((v >> bits[j]) & 1) << j;
    return i;
  };

  // Automaton states reachable under any letters (for the per-valuation table).
  std::vector<char> reach(n, 0);
  std::vector<std::uint32_t> stack{c.automaton.initial()};
  reach[c.automaton.initial()] = 1;
  while (!stack.empty()) {
    const std::uint32_t q = stack.back();
    stack.pop_back();
    for (std::uint32_t e = 0; e < c.automaton.out(q).size(); ++e) {
      const std::uint32_t w = c.automaton.out(q)[e].dst;
      if (reach[w]) continue;
      for (std::uint32_t pc = 0; pc < p.num_classes(); ++pc) {
        if (p.EdgeOptions(p.ClassRepresentative(pc), q, e) != 0) {
          reach[w] = 1;
          stack.push_back(w);
          break;
        }
      }
    }
  }
  for (std::uint32_t q = 0; q < n; ++q) r.reachable_states += reach[q];
  {
    std::vector<std::vector<std::uint32_t>> live(p.num_classes()), dead(p.num_classes());
    std::vector<char> done(p.num_classes(), 0);
    for (std::size_t i = 0; i < count; ++i) {
      const Valuation v = expand(i);
      const std::uint32_t pc = p.ClassOf(v);
      if (!done[pc]) {
        done[pc] = 1;
        for (std::uint32_t q = 0; q < n; ++q) {
          if (!reach[q]) continue;
          (p.DistanceToTarget(v, q) == UINT32_MAX ? dead[pc] : live[pc]).push_back(q);
        }
      }
      DeadlockReport::PerValuation pv;
      pv.sigma_u = v;
      pv.possible = classes[class_of[i]].possible;
      pv.live = live[pc];
      pv.dead = dead[pc];
      r.per_valuation.push_back(std::move(pv));
    }
  }

  // Breadth-first over the planner's run states.
  struct Node {
    std::int64_t parent = -1;
    Valuation sigma = 0;  // the σu of the tick that led here
    int behaviour = -1;
    std::uint32_t state = 0;
  };
  std::vector<Node> nodes;
  std::vector<PlannerState> states;
  std::vector<char> first;
  std::unordered_map<std::string, std::uint32_t> seen;
  std::vector<std::uint32_t> queue;
  auto witness = [&](std::int64_t i, Valuation sigma, const Decision& d) {
    r.verdict = DeadlockReport::Verdict::kDeadlock;
    r.witness.push_back({sigma, d.behaviour, d.state});
    for (; i >= 0; i = nodes[static_cast<std::size_t>(i)].parent) {
      const Node& nd = nodes[static_cast<std::size_t>(i)];
      r.witness.push_back({nd.sigma, nd.behaviour, nd.state});
    }
    std::reverse(r.witness.begin(), r.witness.end());
  };
  auto add = [&](PlannerState&& s, bool is_first, const Node& node) {
    const auto [it, fresh] = seen.emplace(Key(s, is_first), static_cast<std::uint32_t>(states.size()));
    if (!fresh) return;
    states.push_back(std::move(s));
    first.push_back(is_first ? 1 : 0);
    nodes.push_back(node);
    queue.push_back(it->second);
  };
  for (const AnalysisClass& cl : classes) {
    if (!cl.possible || !assumptions.PossibleFirst(cl.rep)) continue;
    PlannerState s = p.InitialState();
    const Decision d = p.Step(s, cl.rep, true);
    if (d.status != PlanStatus::kOk) {
      witness(-1, cl.rep, d);
      r.configurations = states.size();
      return r;
    }
    add(std::move(s), true, Node{-1, cl.rep, d.behaviour, d.state});
  }
  PlannerState next = p.InitialState();
  for (std::size_t head = 0; head < queue.size(); ++head) {
    if (states.size() > options.max_configurations) {
      r.verdict = DeadlockReport::Verdict::kTooLarge;
      r.message = "more than " + std::to_string(options.max_configurations) +
                  " planner run states to explore";
      r.configurations = states.size();
      return r;
    }
    const std::uint32_t i = queue[head];
    const Valuation sigma = states[i].sigma_u;
    const int behaviour = states[i].behaviour;
    const std::uint32_t own = class_of[index_of(sigma)];
    for (std::uint32_t cl = 0; cl < classes.size(); ++cl) {
      if (!classes[cl].possible) continue;
      // The next σu: the class's representative, or, in σu's own class, σu itself
      // (no change) and another member (a change the planner cannot tell apart).
      Valuation candidates[2];
      int ncand = 0;
      if (cl == own) {
        candidates[ncand++] = sigma;
        if (classes[cl].members > 1)
          candidates[ncand++] = classes[cl].rep == sigma ? classes[cl].alt : classes[cl].rep;
      } else {
        candidates[ncand++] = classes[cl].rep;
      }
      for (int j = 0; j < ncand; ++j) {
        const Valuation v = candidates[j];
        if (!assumptions.Allows(first[i] ? 0 : 1, sigma, behaviour, v)) continue;
        next = states[i];
        const Decision d = p.Step(next, v, true);
        if (d.status != PlanStatus::kOk) {
          witness(static_cast<std::int64_t>(i), v, d);
          r.configurations = states.size();
          return r;
        }
        add(std::move(next), false, Node{static_cast<std::int64_t>(i), v, d.behaviour, d.state});
        next = p.InitialState();
      }
    }
  }
  r.configurations = states.size();
  r.verdict = DeadlockReport::Verdict::kHolds;
  return r;
}

// --- The run's word and its verdict -------------------------------------------------

WordJudge::WordJudge(const Planner& planner)
    : planner_(planner), set_(planner.num_states(), 0), next_(planner.num_states(), 0) {
  set_[planner.config().automaton.initial()] = 1;
}

void WordJudge::Letter(Valuation sigma_u, int behaviour) noexcept {
  const automata::Automaton& a = planner_.config().automaton;
  const logic::Letter l = LetterOf(planner_.config(), sigma_u, behaviour);
  std::fill(next_.begin(), next_.end(), 0);
  bool any = false;
  for (std::uint32_t q = 0; q < set_.size(); ++q) {
    if (!set_[q]) continue;
    for (const automata::Edge& e : a.out(q)) {
      if (automata::Matches(e.label, l)) {
        next_[e.dst] = 1;
        any = true;
      }
    }
  }
  set_.swap(next_);
  if (!any && !violated_) {
    violated_ = true;
    violated_at_ = length_;
  }
  ++length_;
}

std::vector<std::uint32_t> WordJudge::states() const {
  std::vector<std::uint32_t> out;
  for (std::uint32_t q = 0; q < set_.size(); ++q) {
    if (set_[q]) out.push_back(q);
  }
  return out;
}

// From the state set, the prefix, then the product of the automaton with the cycle's
// positions: accepted when a reachable cycle of the product passes an accepting state.
bool WordJudge::Accepts(const std::vector<std::pair<Valuation, int>>& prefix,
                        const std::vector<std::pair<Valuation, int>>& cycle) const {
  if (cycle.empty() || violated_) return false;
  const automata::Automaton& a = planner_.config().automaton;
  const std::uint32_t n = a.num_states();
  std::vector<char> set = set_, next(n, 0);
  for (const auto& [v, b] : prefix) {
    const logic::Letter l = LetterOf(planner_.config(), v, b);
    std::fill(next.begin(), next.end(), 0);
    for (std::uint32_t q = 0; q < n; ++q) {
      if (!set[q]) continue;
      for (const automata::Edge& e : a.out(q)) {
        if (automata::Matches(e.label, l)) next[e.dst] = 1;
      }
    }
    set.swap(next);
  }
  const std::size_t len = cycle.size();
  std::vector<logic::Letter> letters;
  for (const auto& [v, b] : cycle) letters.push_back(LetterOf(planner_.config(), v, b));
  // Product nodes (q, i) as q * len + i; successors on the letter at position i.
  const std::size_t nodes = static_cast<std::size_t>(n) * len;
  auto successors = [&](std::size_t node, std::vector<std::size_t>& out) {
    out.clear();
    const std::uint32_t q = static_cast<std::uint32_t>(node / len);
    const std::size_t i = node % len;
    for (const automata::Edge& e : a.out(q)) {
      if (automata::Matches(e.label, letters[i])) {
        out.push_back(static_cast<std::size_t>(e.dst) * len + (i + 1) % len);
      }
    }
  };
  // Iterative Tarjan over the nodes reachable from the start.
  constexpr std::size_t kUnseen = ~std::size_t{0};
  std::vector<std::size_t> index(nodes, kUnseen), low(nodes, 0), stack;
  std::vector<char> on_stack(nodes, 0);
  std::size_t counter = 0;
  struct Frame {
    std::size_t node;
    std::vector<std::size_t> succ;
    std::size_t next = 0;
  };
  for (std::uint32_t q0 = 0; q0 < n; ++q0) {
    if (!set[q0]) continue;
    const std::size_t root = static_cast<std::size_t>(q0) * len;
    if (index[root] != kUnseen) continue;
    std::vector<Frame> calls;
    calls.push_back({root, {}, 0});
    successors(root, calls.back().succ);
    index[root] = low[root] = counter++;
    stack.push_back(root);
    on_stack[root] = 1;
    while (!calls.empty()) {
      Frame& f = calls.back();
      if (f.next < f.succ.size()) {
        const std::size_t w = f.succ[f.next++];
        if (index[w] == kUnseen) {
          index[w] = low[w] = counter++;
          stack.push_back(w);
          on_stack[w] = 1;
          Frame g{w, {}, 0};
          successors(w, g.succ);
          calls.push_back(std::move(g));
        } else if (on_stack[w]) {
          low[f.node] = std::min(low[f.node], index[w]);
        }
        continue;
      }
      const std::size_t v = f.node;
      if (low[v] == index[v]) {
        // An SCC: accepting when it has a cycle through an accepting state.
        std::vector<std::size_t> comp;
        while (true) {
          const std::size_t w = stack.back();
          stack.pop_back();
          on_stack[w] = 0;
          comp.push_back(w);
          if (w == v) break;
        }
        bool cyclic = comp.size() > 1;
        if (!cyclic) {
          std::vector<std::size_t> succ;
          successors(v, succ);
          cyclic = std::find(succ.begin(), succ.end(), v) != succ.end();
        }
        if (cyclic) {
          for (const std::size_t w : comp) {
            if (a.is_accepting(static_cast<std::uint32_t>(w / len))) return true;
          }
        }
      }
      calls.pop_back();
      if (!calls.empty()) low[calls.back().node] = std::min(low[calls.back().node], low[v]);
    }
  }
  return false;
}

WordVerdict WordJudge::Finish(const PlannerState& end) const {
  WordVerdict v;
  v.letters = length_;
  if (violated_) {
    v.violated = true;
    v.violated_at = violated_at_;
    return v;
  }
  if (!end.started) return v;
  if (end.last.status == PlanStatus::kRejected) {
    v.violated = true;
    v.violated_at = length_;
    return v;
  }
  if (end.last.status == PlanStatus::kDeadlock || end.behaviour < 0) {
    v.deadlocked = true;
    return v;
  }
  // The plan from the last run state: its first step is the period running now.
  const PlanWalk walk = planner_.Walk(end.sigma_u, end.committed, end.behaviour);
  std::vector<std::pair<Valuation, int>> prefix, cycle;
  for (std::size_t i = 0; i < walk.steps.size(); ++i) {
    (i < walk.loop_start ? prefix : cycle).emplace_back(end.sigma_u, walk.steps[i].behaviour);
  }
  v.continuation = Accepts(prefix, cycle);
  return v;
}

WordVerdict JudgeWord(const Planner& planner, const std::vector<std::pair<Valuation, int>>& letters,
                      const PlannerState& end) {
  WordJudge judge(planner);
  for (const auto& [v, b] : letters) judge.Letter(v, b);
  return judge.Finish(end);
}

}  // namespace rtlplan::task
