#include "rtlplan/task/planner.h"

#include <algorithm>
#include <bit>
#include <limits>
#include <stdexcept>

namespace rtlplan::task {
namespace {
constexpr std::uint32_t kInf = std::numeric_limits<std::uint32_t>::max();
constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
}  // namespace

// Per-σu tables, sized once; Compute() fills them without allocating.
struct Planner::Tables {
  std::vector<std::uint64_t> options;   // per edge: behaviours allowed (bit b)
  std::vector<std::uint32_t> distance;  // per state: >= 1 step to a target, kInf if none
  std::vector<std::uint8_t> target;     // per state: accepting and on a cycle
  // Scratch for the cycle test (iterative Tarjan) and the BFS.
  std::vector<std::uint32_t> index, low, comp, stack, call, cursor;
  std::vector<std::uint8_t> on_stack;
  std::vector<std::uint32_t> comp_size;
  bool valid = false;

  Tables(std::size_t states, std::size_t edges)
      : options(edges),
        distance(states),
        target(states),
        index(states),
        low(states),
        comp(states),
        stack(states),
        call(states),
        cursor(states),
        on_stack(states),
        comp_size(states) {}
};

Planner::Planner(PlannerConfig config) : config_(std::move(config)) {
  const automata::Automaton& a = config_.automaton;
  if (!a.state_based()) {
    throw std::invalid_argument("Planner: the automaton must have state-based acceptance");
  }
  if (config_.controllable.empty() || config_.controllable.size() > 64) {
    throw std::invalid_argument("Planner: 1 to 64 behaviours (got " +
                                std::to_string(config_.controllable.size()) + ")");
  }
  if (config_.uncontrollable.size() > 63) {
    throw std::invalid_argument("Planner: at most 63 observations");
  }
  std::vector<int> seen(a.aps().size(), 0);
  for (const int v : config_.controllable) {
    if (v < 0 || static_cast<std::size_t>(v) >= a.aps().size() || seen[v]++) {
      throw std::invalid_argument("Planner: controllable proposition index " + std::to_string(v) +
                                  " is out of range or listed twice");
    }
  }
  for (const int v : config_.uncontrollable) {
    if (v < 0 || static_cast<std::size_t>(v) >= a.aps().size() || seen[v]++) {
      throw std::invalid_argument("Planner: uncontrollable proposition index " + std::to_string(v) +
                                  " is out of range or listed twice");
    }
  }
  config_.durative.resize(config_.controllable.size(), false);
  if (config_.fallback < -1 || config_.fallback >= static_cast<int>(config_.controllable.size())) {
    throw std::invalid_argument("Planner: fallback behaviour " + std::to_string(config_.fallback) +
                                " is out of range");
  }
  if (a.num_states() == 0) throw std::invalid_argument("Planner: the automaton has no state");

  // Flatten the edges.
  const std::uint32_t n = a.num_states();
  first_edge_.assign(n + 1, 0);
  in_edges_.assign(n, {});
  for (std::uint32_t q = 0; q < n; ++q) {
    first_edge_[q] = static_cast<std::uint32_t>(edge_src_.size());
    for (const automata::Edge& e : a.out(q)) {
      in_edges_[e.dst].push_back(static_cast<std::uint32_t>(edge_src_.size()));
      edge_src_.push_back(q);
      edge_dst_.push_back(e.dst);
      edge_label_.push_back(e.label);
    }
  }
  first_edge_[n] = static_cast<std::uint32_t>(edge_src_.size());
  queue_.resize(n);
  set_.assign((n + 63) / 64, 0);
  next_set_.assign((n + 63) / 64, 0);

  // Every σu up front when there are few enough; a cache of slots otherwise.
  const std::size_t k = config_.uncontrollable.size();
  const bool all = k < 63 && (std::uint64_t{1} << k) <= config_.max_precomputed;
  if (all) {
    tables_.resize(std::size_t{1} << k);
    for (std::size_t v = 0; v < tables_.size(); ++v) {
      tables_[v] = new Tables(n, edge_src_.size());
      Compute(v, *tables_[v]);
    }
  } else {
    const std::size_t slots = std::max<std::size_t>(1, config_.cache_slots);
    for (std::size_t i = 0; i < slots; ++i) cache_.push_back(new Tables(n, edge_src_.size()));
    cache_key_.assign(slots, 0);
    cache_use_.assign(slots, 0);
  }
  Reset();
}

Planner::~Planner() {
  for (Tables* t : tables_) delete t;
  for (Tables* t : cache_) delete t;
}

void Planner::Reset() noexcept {
  std::fill(set_.begin(), set_.end(), 0);
  started_ = false;
  current_behaviour_ = -1;
  committed_ = config_.automaton.initial();
  last_ = Decision{};
}

// The tables of σu: precomputed, else the cache (least recently used slot refilled).
const Planner::Tables& Planner::TablesFor(Valuation sigma_u) const noexcept {
  const std::size_t k = config_.uncontrollable.size();
  const Valuation mask = k >= 64 ? ~Valuation{0} : ((Valuation{1} << k) - 1);
  sigma_u &= mask;
  if (!tables_.empty()) return *tables_[sigma_u];
  ++clock_;
  std::size_t victim = 0;
  for (std::size_t i = 0; i < cache_.size(); ++i) {
    if (cache_[i]->valid && cache_key_[i] == sigma_u) {
      cache_use_[i] = clock_;
      return *cache_[i];
    }
    if (cache_use_[i] < cache_use_[victim]) victim = i;
  }
  Compute(sigma_u, *cache_[victim]);
  cache_key_[victim] = sigma_u;
  cache_use_[victim] = clock_;
  return *cache_[victim];
}

void Planner::Compute(Valuation sigma_u, Tables& t) const noexcept {
  const std::uint32_t n = num_states();
  const std::size_t m = edge_src_.size();
  // The letter bits of σu.
  automata::Letter base = 0;
  for (std::size_t i = 0; i < config_.uncontrollable.size(); ++i) {
    if ((sigma_u >> i) & 1) base |= automata::Letter{1} << config_.uncontrollable[i];
  }
  // Options of every edge: the one-hot behaviours its label admits with σu.
  for (std::size_t e = 0; e < m; ++e) {
    std::uint64_t opts = 0;
    for (std::size_t b = 0; b < config_.controllable.size(); ++b) {
      const automata::Letter letter = base | (automata::Letter{1} << config_.controllable[b]);
      if (automata::Matches(edge_label_[e], letter)) opts |= std::uint64_t{1} << b;
    }
    t.options[e] = opts;
  }
  // SCCs of the restricted graph (iterative Tarjan) to find accepting states on cycles.
  constexpr std::uint32_t kUnvisited = kNone;
  std::fill(t.index.begin(), t.index.end(), kUnvisited);
  std::fill(t.on_stack.begin(), t.on_stack.end(), 0);
  std::uint32_t next_index = 0, sp = 0, cp = 0, ncomp = 0;
  for (std::uint32_t root = 0; root < n; ++root) {
    if (t.index[root] != kUnvisited) continue;
    t.index[root] = t.low[root] = next_index++;
    t.stack[sp++] = root;
    t.on_stack[root] = 1;
    t.call[cp++] = root;
    t.cursor[root] = first_edge_[root];
    while (cp > 0) {
      const std::uint32_t v = t.call[cp - 1];
      if (t.cursor[v] < first_edge_[v + 1]) {
        const std::uint32_t e = t.cursor[v]++;
        if (t.options[e] == 0) continue;
        const std::uint32_t w = edge_dst_[e];
        if (t.index[w] == kUnvisited) {
          t.index[w] = t.low[w] = next_index++;
          t.stack[sp++] = w;
          t.on_stack[w] = 1;
          t.call[cp++] = w;
          t.cursor[w] = first_edge_[w];
        } else if (t.on_stack[w]) {
          t.low[v] = std::min(t.low[v], t.index[w]);
        }
        continue;
      }
      if (t.low[v] == t.index[v]) {
        std::uint32_t size = 0;
        while (true) {
          const std::uint32_t w = t.stack[--sp];
          t.on_stack[w] = 0;
          t.comp[w] = ncomp;
          ++size;
          if (w == v) break;
        }
        t.comp_size[ncomp++] = size;
      }
      --cp;
      if (cp > 0) {
        const std::uint32_t u = t.call[cp - 1];
        t.low[u] = std::min(t.low[u], t.low[v]);
      }
    }
  }
  for (std::uint32_t q = 0; q < n; ++q) {
    bool cyclic = t.comp_size[t.comp[q]] > 1;
    for (std::uint32_t e = first_edge_[q]; e < first_edge_[q + 1] && !cyclic; ++e) {
      cyclic = t.options[e] != 0 && edge_dst_[e] == q;
    }
    t.target[q] = cyclic && config_.automaton.is_accepting(q);
  }
  // Backward BFS: distance[s] = min over enabled s -> u of 1 + (target[u] ? 0 : distance[u]).
  std::fill(t.distance.begin(), t.distance.end(), kInf);
  std::uint32_t head = 0, tail = 0;
  for (std::uint32_t u = 0; u < n; ++u) {
    if (!t.target[u]) continue;
    for (const std::uint32_t e : in_edges_[u]) {
      const std::uint32_t s = edge_src_[e];
      if (t.options[e] != 0 && t.distance[s] == kInf) {
        t.distance[s] = 1;
        queue_[tail++] = s;
      }
    }
  }
  while (head < tail) {
    const std::uint32_t u = queue_[head++];
    if (t.target[u]) continue;  // entering a target costs nothing more
    for (const std::uint32_t e : in_edges_[u]) {
      const std::uint32_t s = edge_src_[e];
      if (t.options[e] != 0 && t.distance[s] == kInf) {
        t.distance[s] = t.distance[u] + 1;
        queue_[tail++] = s;
      }
    }
  }
  t.valid = true;
}

Decision Planner::Tick(Valuation sigma_u, bool behaviour_complete) noexcept {
  const std::size_t k = config_.uncontrollable.size();
  sigma_u &= k >= 64 ? ~Valuation{0} : ((Valuation{1} << k) - 1);
  const std::uint32_t n = num_states();
  Decision d;
  bool replan = false;
  if (!started_) {
    set_[committed_ / 64] |= std::uint64_t{1} << (committed_ % 64);
    started_ = true;
    replan = true;
  } else {
    const bool changed = sigma_u != last_sigma_u_;
    // A durative behaviour continues until complete or until σu changes.
    const bool following = last_.status == PlanStatus::kOk || last_.status == PlanStatus::kHolding;
    if (current_behaviour_ >= 0 && config_.durative[current_behaviour_] && !behaviour_complete &&
        !changed && following) {
      d = last_;
      d.status = PlanStatus::kHolding;
      d.replanned = false;
      last_ = d;
      return d;
    }
    if (last_.status == PlanStatus::kRejected) {
      d = last_;
      d.replanned = false;
      return d;
    }
    // Step the automaton with the letter of the period that ended: (σu then, behaviour then).
    if (current_behaviour_ >= 0) {
      automata::Letter letter = automata::Letter{1} << config_.controllable[current_behaviour_];
      for (std::size_t i = 0; i < k; ++i) {
        if ((last_sigma_u_ >> i) & 1) letter |= automata::Letter{1} << config_.uncontrollable[i];
      }
      std::fill(next_set_.begin(), next_set_.end(), 0);
      bool committed_kept = false;
      const std::uint32_t committed_edge = first_edge_[committed_] + last_.edge;
      for (std::uint32_t q = 0; q < n; ++q) {
        if (((set_[q / 64] >> (q % 64)) & 1) == 0) continue;
        for (std::uint32_t e = first_edge_[q]; e < first_edge_[q + 1]; ++e) {
          if (!automata::Matches(edge_label_[e], letter)) continue;
          const std::uint32_t w = edge_dst_[e];
          next_set_[w / 64] |= std::uint64_t{1} << (w % 64);
          if (e == committed_edge && following) committed_kept = true;
        }
      }
      set_.swap(next_set_);
      if (committed_kept) {
        committed_ = edge_dst_[committed_edge];
      } else {
        replan = true;
      }
    }
    if (changed) replan = true;
  }
  d.num_states_in_set = 0;
  for (const std::uint64_t w : set_) d.num_states_in_set += std::popcount(w);
  if (d.num_states_in_set == 0) {
    d.status = PlanStatus::kRejected;
    d.behaviour = config_.fallback;
    d.replanned = true;
    last_sigma_u_ = sigma_u;
    current_behaviour_ = -1;
    last_ = d;
    return d;
  }
  const Tables& t = TablesFor(sigma_u);
  // Commit to the state of the set with the shortest way to a target (ties: lowest id).
  if (replan || t.distance[committed_] == kInf ||
      ((set_[committed_ / 64] >> (committed_ % 64)) & 1) == 0) {
    std::uint32_t best = kNone, best_d = kInf;
    for (std::uint32_t q = 0; q < n; ++q) {
      if (((set_[q / 64] >> (q % 64)) & 1) == 0) continue;
      if (best == kNone || t.distance[q] < best_d) {
        best = q;
        best_d = t.distance[q];
      }
    }
    committed_ = best;
    replan = true;
  }
  d.replanned = replan;
  d.state = committed_;
  d.distance = t.distance[committed_];
  if (d.distance == kInf) {
    d.status = PlanStatus::kDeadlock;
    d.behaviour = config_.fallback;
    d.next_state = committed_;
  } else {
    const Choice c = ChooseIn(t, committed_, current_behaviour_);
    d.behaviour = c.behaviour;
    d.edge = c.edge;
    d.next_state = c.next_state;
    d.status = PlanStatus::kOk;
  }
  last_sigma_u_ = sigma_u;
  // The behaviour that runs now is the next letter's controllable part (the fallback
  // on deadlock; none when holding still).
  current_behaviour_ = d.behaviour;
  last_ = d;
  return d;
}

// The edge that keeps the distance from `state` (which must be finite), preferring one
// that allows `current` (no needless switch of behaviour), else the lowest edge and
// behaviour.
Planner::Choice Planner::ChooseIn(const Tables& t, std::uint32_t state,
                                  int current) const noexcept {
  const std::uint32_t want = t.distance[state];
  std::uint32_t chosen = kNone;
  for (std::uint32_t e = first_edge_[state]; e < first_edge_[state + 1]; ++e) {
    if (t.options[e] == 0) continue;
    const std::uint32_t w = edge_dst_[e];
    const std::uint32_t cost = t.target[w] ? 1 : (t.distance[w] == kInf ? kInf : t.distance[w] + 1);
    if (cost != want) continue;
    if (chosen == kNone) chosen = e;
    if (current >= 0 && ((t.options[e] >> current) & 1)) {
      chosen = e;
      break;
    }
  }
  Choice c;
  if (chosen == kNone) return c;
  const std::uint64_t opts = t.options[chosen];
  c.behaviour = current >= 0 && ((opts >> current) & 1) ? current : std::countr_zero(opts);
  c.edge = chosen - first_edge_[state];
  c.next_state = edge_dst_[chosen];
  c.distance = want;
  return c;
}

Planner::Choice Planner::Choose(Valuation sigma_u, std::uint32_t state, int current) const {
  if (state >= num_states()) throw std::invalid_argument("Choose: state out of range");
  const Tables& t = TablesFor(sigma_u);
  if (t.distance[state] == kInf) return Choice{};
  return ChooseIn(t, state, current);
}

std::uint32_t Planner::DistanceToTarget(Valuation sigma_u, std::uint32_t state) const {
  if (state >= num_states()) throw std::invalid_argument("DistanceToTarget: state out of range");
  return TablesFor(sigma_u).distance[state];
}

std::uint64_t Planner::EdgeOptions(Valuation sigma_u, std::uint32_t state,
                                   std::uint32_t edge) const {
  if (state >= num_states() || first_edge_[state] + edge >= first_edge_[state + 1]) {
    throw std::invalid_argument("EdgeOptions: state or edge out of range");
  }
  return TablesFor(sigma_u).options[first_edge_[state] + edge];
}

Explanation Planner::Explain() const {
  Explanation x;
  for (std::uint32_t q = 0; q < num_states(); ++q) {
    if ((set_[q / 64] >> (q % 64)) & 1) x.state_set.push_back(q);
  }
  const automata::Automaton& a = config_.automaton;
  const Decision& d = last_;
  if (!started_) {
    x.reason = "no decision yet";
    return x;
  }
  if (d.behaviour >= 0) x.behaviour = a.aps()[config_.controllable[d.behaviour]];
  switch (d.status) {
    case PlanStatus::kRejected:
      x.reason = "the observed run left every automaton state: the specification is violated";
      return x;
    case PlanStatus::kDeadlock:
      x.reason = "no accepting lasso is reachable from state " + std::to_string(d.state) +
                 " under the current observations: fallback behaviour";
      return x;
    default:
      break;
  }
  // Follow the plan: best edges to a target, then around to a target again.
  const Tables& t = TablesFor(last_sigma_u_);
  std::uint32_t q = d.state;
  x.plan.push_back(q);
  int targets_seen = 0;
  for (std::uint32_t step = 0; step < 2 * num_states() + 2 && targets_seen < 2; ++step) {
    std::uint32_t next = kNone;
    for (std::uint32_t e = first_edge_[q]; e < first_edge_[q + 1]; ++e) {
      if (t.options[e] == 0) continue;
      const std::uint32_t w = edge_dst_[e];
      const std::uint32_t cost =
          t.target[w] ? 1 : (t.distance[w] == kInf ? kInf : t.distance[w] + 1);
      if (cost == t.distance[q]) {
        next = w;
        break;
      }
    }
    if (next == kNone) break;
    q = next;
    x.plan.push_back(q);
    if (t.target[q]) ++targets_seen;
  }
  if (first_edge_[d.state] + d.edge < first_edge_[d.state + 1]) {
    x.edge_label = automata::LabelToString(edge_label_[first_edge_[d.state] + d.edge], a.aps());
  }
  x.reason = std::string(d.status == PlanStatus::kHolding ? "holding " : "") + "behaviour " +
             x.behaviour + " takes edge " + std::to_string(d.state) + " -> " +
             std::to_string(d.next_state) + " [" + x.edge_label + "], " +
             std::to_string(d.distance) + " step(s) from an accepting state on a cycle" +
             (d.replanned ? " (replanned)" : "");
  return x;
}

}  // namespace rtlplan::task
