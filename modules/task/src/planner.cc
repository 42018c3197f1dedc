#include "rtlplan/task/planner.h"

#include <algorithm>
#include <bit>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <unordered_map>

namespace rtlplan::task {
namespace {
constexpr std::uint32_t kInf = std::numeric_limits<std::uint32_t>::max();
constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

bool InSet(const std::vector<std::uint64_t>& set, std::uint32_t q) noexcept {
  return ((set[q / 64] >> (q % 64)) & 1) != 0;
}
}  // namespace

const char* PlanStatusName(PlanStatus status) noexcept {
  switch (status) {
    case PlanStatus::kOk:
      return "ok";
    case PlanStatus::kHolding:
      return "holding";
    case PlanStatus::kDeadlock:
      return "deadlock";
    case PlanStatus::kRejected:
      return "rejected";
  }
  return "?";
}

std::optional<PlanStatus> ParsePlanStatus(std::string_view name) noexcept {
  for (const PlanStatus s : kPlanStatuses)
    if (name == PlanStatusName(s)) return s;
  return std::nullopt;
}

std::string PlanStatusNames() {
  std::string out;
  const std::size_t n = std::size(kPlanStatuses);
  for (std::size_t i = 0; i < n; ++i)
    out +=
        std::string(i == 0 ? "" : (i + 1 == n ? " or " : ", ")) + PlanStatusName(kPlanStatuses[i]);
  return out;
}

// Per-class tables, sized once; Compute() fills them without allocating.
struct Planner::Tables {
  std::vector<std::uint64_t> options;   // per edge: behaviours allowed (bit b)
  std::vector<std::uint32_t> distance;  // per state: >= 1 step to a target, kInf if none
  std::vector<std::uint8_t> target;     // per state: accepting and on a cycle
  bool valid = false;

  Tables(std::size_t states, std::size_t edges)
      : options(edges), distance(states), target(states) {}
};

// Scratch for the cycle test (iterative Tarjan) and the backward BFS.
struct Planner::Scratch {
  std::vector<std::uint32_t> index, low, comp, stack, call, cursor, comp_size, queue;
  std::vector<std::uint8_t> on_stack;
  explicit Scratch(std::size_t n)
      : index(n),
        low(n),
        comp(n),
        stack(n),
        call(n),
        cursor(n),
        comp_size(n),
        queue(n),
        on_stack(n) {}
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
    throw std::invalid_argument("Planner: at most 63 observations (got " +
                                std::to_string(config_.uncontrollable.size()) + ")");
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
  const std::size_t k = config_.uncontrollable.size();
  mask_ = k == 0 ? 0 : (~Valuation{0} >> (64 - k));

  // Flatten the edges; note which observations occur on them.
  const std::uint32_t n = a.num_states();
  first_edge_.assign(n + 1, 0);
  in_edges_.assign(n, {});
  std::uint64_t care = 0;
  for (std::uint32_t q = 0; q < n; ++q) {
    first_edge_[q] = static_cast<std::uint32_t>(edge_src_.size());
    for (const automata::Edge& e : a.out(q)) {
      in_edges_[e.dst].push_back(static_cast<std::uint32_t>(edge_src_.size()));
      edge_src_.push_back(q);
      edge_dst_.push_back(e.dst);
      edge_label_.push_back(e.label);
      for (const automata::Cube& c : e.label) care |= c.care;
    }
  }
  first_edge_[n] = static_cast<std::uint32_t>(edge_src_.size());
  for (std::size_t i = 0; i < k; ++i) {
    if ((care >> config_.uncontrollable[i]) & 1) {
      relevant_ |= Valuation{1} << i;
      relevant_bits_.push_back(static_cast<int>(i));
    }
  }
  scratch_ = new Scratch(n);
  next_set_.assign((n + 63) / 64, 0);

  // Classes and their tables up front when they are few enough; a cache otherwise.
  if (relevant_bits_.size() <= static_cast<std::size_t>(kMaxClassObservations)) BuildClasses();
  const std::size_t slots = std::max<std::size_t>(1, config_.cache_slots);
  if (has_classes() && num_classes_ <= config_.max_precomputed) {
    tables_.resize(num_classes_);
    for (std::uint32_t c = 0; c < num_classes_; ++c) {
      tables_[c] = new Tables(n, edge_src_.size());
      Compute(class_rep_[c], *tables_[c]);
    }
  } else {
    for (std::size_t i = 0; i < slots; ++i) cache_.push_back(new Tables(n, edge_src_.size()));
    cache_key_.assign(slots, 0);
    cache_use_.assign(slots, 0);
  }
  run_ = InitialState();
}

Planner::~Planner() {
  for (Tables* t : tables_) delete t;
  for (Tables* t : cache_) delete t;
  delete scratch_;
}

// Valuations of the relevant observations are grouped by the options they give
// every edge. The options come from the distinct observation cubes of the labels:
// for each (edge, behaviour), the set of cubes of the label that the behaviour's
// one-hot letter can match, restricted to the observations; the distinct such sets
// ("uses") decide everything, so a valuation's signature is which uses it meets.
void Planner::BuildClasses() {
  const std::size_t r = relevant_bits_.size();
  const std::size_t count = std::size_t{1} << r;
  const std::size_t m = edge_src_.size();
  const std::size_t nb = config_.controllable.size();
  automata::Letter beh_mask = 0;
  for (const int v : config_.controllable) beh_mask |= automata::Letter{1} << v;
  automata::Letter obs_mask = 0;
  for (const int v : config_.uncontrollable) obs_mask |= automata::Letter{1} << v;
  // Observation cubes, deduplicated, and each (edge, behaviour)'s set of them.
  std::vector<automata::Cube> cubes;
  std::vector<std::vector<std::uint32_t>> uses_of(m * nb);
  for (std::size_t e = 0; e < m; ++e) {
    for (std::size_t b = 0; b < nb; ++b) {
      const automata::Letter beh = automata::Letter{1} << config_.controllable[b];
      for (const automata::Cube& c : edge_label_[e]) {
        // The behaviour part must agree with the one-hot letter of b; propositions that
        // are neither behaviours nor observations are false in letters.
        if (((beh ^ c.value) & c.care & beh_mask) != 0) continue;
        const std::uint64_t other = c.care & ~beh_mask & ~obs_mask;
        if ((c.value & other) != 0) continue;
        const automata::Cube oc{c.care & obs_mask, c.value & obs_mask};
        std::uint32_t id = 0;
        while (id < cubes.size() && !(cubes[id] == oc)) ++id;
        if (id == cubes.size()) cubes.push_back(oc);
        uses_of[e * nb + b].push_back(id);
      }
    }
  }
  // The distinct uses, as bitsets over the cubes.
  const std::size_t words = (cubes.size() + 63) / 64;
  std::vector<std::uint64_t> uses;  // uses × words
  {
    std::vector<std::uint64_t> mask(words);
    for (const auto& u : uses_of) {
      if (u.empty()) continue;
      std::fill(mask.begin(), mask.end(), 0);
      for (const std::uint32_t c : u) mask[c / 64] |= std::uint64_t{1} << (c % 64);
      bool known = false;
      for (std::size_t k = 0; k + words <= uses.size() && !known; k += words) {
        known = std::equal(mask.begin(), mask.end(), uses.begin() + static_cast<std::ptrdiff_t>(k));
      }
      if (!known) uses.insert(uses.end(), mask.begin(), mask.end());
    }
  }
  const std::size_t num_uses = words == 0 ? 0 : uses.size() / words;
  const std::size_t sig_words = (num_uses + 63) / 64;
  // Each valuation's signature: which uses it meets; classes by signature.
  class_of_.assign(count, 0);
  std::vector<std::uint64_t> truth(words), signature(sig_words), signatures;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> by_hash;
  for (std::size_t i = 0; i < count; ++i) {
    Valuation sigma = 0;
    for (std::size_t j = 0; j < r; ++j) {
      if ((i >> j) & 1) sigma |= Valuation{1} << relevant_bits_[j];
    }
    const automata::Letter letter = LetterOf(sigma, -1);
    std::fill(truth.begin(), truth.end(), 0);
    for (std::size_t c = 0; c < cubes.size(); ++c) {
      if (((letter ^ cubes[c].value) & cubes[c].care) == 0)
        truth[c / 64] |= std::uint64_t{1} << (c % 64);
    }
    std::fill(signature.begin(), signature.end(), 0);
    std::uint64_t hash = 1469598103934665603ull;
    for (std::size_t u = 0; u < num_uses; ++u) {
      bool meets = false;
      for (std::size_t w = 0; w < words && !meets; ++w)
        meets = (truth[w] & uses[u * words + w]) != 0;
      if (meets) signature[u / 64] |= std::uint64_t{1} << (u % 64);
    }
    for (const std::uint64_t w : signature) hash = (hash ^ w) * 1099511628211ull;
    std::vector<std::uint32_t>& bucket = by_hash[hash];
    std::uint32_t id = UINT32_MAX;
    for (const std::uint32_t c : bucket) {
      if (std::equal(signature.begin(), signature.end(),
                     signatures.begin() + static_cast<std::ptrdiff_t>(c * sig_words))) {
        id = c;
        break;
      }
    }
    if (id == UINT32_MAX) {
      id = static_cast<std::uint32_t>(class_rep_.size());
      class_rep_.push_back(sigma);
      signatures.insert(signatures.end(), signature.begin(), signature.end());
      bucket.push_back(id);
    }
    class_of_[i] = id;
  }
  num_classes_ = static_cast<std::uint32_t>(class_rep_.size());
}

std::uint32_t Planner::ClassOf(Valuation sigma_u) const noexcept {
  std::size_t index = 0;
  for (std::size_t j = 0; j < relevant_bits_.size(); ++j) {
    index |= static_cast<std::size_t>((sigma_u >> relevant_bits_[j]) & 1) << j;
  }
  return class_of_[index];
}

automata::Letter Planner::LetterOf(Valuation sigma_u, int behaviour) const noexcept {
  automata::Letter letter = 0;
  for (std::size_t i = 0; i < config_.uncontrollable.size(); ++i) {
    if ((sigma_u >> i) & 1) letter |= automata::Letter{1} << config_.uncontrollable[i];
  }
  if (behaviour >= 0) letter |= automata::Letter{1} << config_.controllable[behaviour];
  return letter;
}

PlannerState Planner::InitialState() const {
  PlannerState s;
  s.set.assign((num_states() + 63) / 64, 0);
  s.committed = config_.automaton.initial();
  return s;
}

void Planner::Reset() noexcept {
  std::fill(run_.set.begin(), run_.set.end(), 0);
  run_.sigma_u = 0;
  run_.behaviour = -1;
  run_.committed = config_.automaton.initial();
  run_.started = false;
  run_.last = Decision{};
}

// The tables of σu: precomputed for its class, else the cache (least recently used
// slot refilled), keyed by class or, without classes, by the relevant bits of σu.
const Planner::Tables& Planner::TablesFor(Valuation sigma_u) const noexcept {
  sigma_u &= mask_;
  Valuation key = sigma_u & relevant_;
  if (has_classes()) {
    key = ClassOf(sigma_u);
    if (!tables_.empty()) return *tables_[key];
  }
  ++clock_;
  std::size_t victim = 0;
  for (std::size_t i = 0; i < cache_.size(); ++i) {
    if (cache_[i]->valid && cache_key_[i] == key) {
      cache_use_[i] = clock_;
      return *cache_[i];
    }
    if (cache_use_[i] < cache_use_[victim]) victim = i;
  }
  Compute(sigma_u, *cache_[victim]);
  cache_key_[victim] = key;
  cache_use_[victim] = clock_;
  return *cache_[victim];
}

void Planner::Compute(Valuation sigma_u, Tables& t) const noexcept {
  const std::uint32_t n = num_states();
  const std::size_t m = edge_src_.size();
  Scratch& s = *scratch_;
  // Options of every edge: the one-hot behaviours its label admits with σu.
  const automata::Letter base = LetterOf(sigma_u, -1);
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
  std::fill(s.index.begin(), s.index.end(), kUnvisited);
  std::fill(s.on_stack.begin(), s.on_stack.end(), 0);
  std::uint32_t next_index = 0, sp = 0, cp = 0, ncomp = 0;
  for (std::uint32_t root = 0; root < n; ++root) {
    if (s.index[root] != kUnvisited) continue;
    s.index[root] = s.low[root] = next_index++;
    s.stack[sp++] = root;
    s.on_stack[root] = 1;
    s.call[cp++] = root;
    s.cursor[root] = first_edge_[root];
    while (cp > 0) {
      const std::uint32_t v = s.call[cp - 1];
      if (s.cursor[v] < first_edge_[v + 1]) {
        const std::uint32_t e = s.cursor[v]++;
        if (t.options[e] == 0) continue;
        const std::uint32_t w = edge_dst_[e];
        if (s.index[w] == kUnvisited) {
          s.index[w] = s.low[w] = next_index++;
          s.stack[sp++] = w;
          s.on_stack[w] = 1;
          s.call[cp++] = w;
          s.cursor[w] = first_edge_[w];
        } else if (s.on_stack[w]) {
          s.low[v] = std::min(s.low[v], s.index[w]);
        }
        continue;
      }
      if (s.low[v] == s.index[v]) {
        std::uint32_t size = 0;
        while (true) {
          const std::uint32_t w = s.stack[--sp];
          s.on_stack[w] = 0;
          s.comp[w] = ncomp;
          ++size;
          if (w == v) break;
        }
        s.comp_size[ncomp++] = size;
      }
      --cp;
      if (cp > 0) {
        const std::uint32_t u = s.call[cp - 1];
        s.low[u] = std::min(s.low[u], s.low[v]);
      }
    }
  }
  for (std::uint32_t q = 0; q < n; ++q) {
    bool cyclic = s.comp_size[s.comp[q]] > 1;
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
      const std::uint32_t src = edge_src_[e];
      if (t.options[e] != 0 && t.distance[src] == kInf) {
        t.distance[src] = 1;
        s.queue[tail++] = src;
      }
    }
  }
  while (head < tail) {
    const std::uint32_t u = s.queue[head++];
    if (t.target[u]) continue;  // entering a target costs nothing more
    for (const std::uint32_t e : in_edges_[u]) {
      const std::uint32_t src = edge_src_[e];
      if (t.options[e] != 0 && t.distance[src] == kInf) {
        t.distance[src] = t.distance[u] + 1;
        s.queue[tail++] = src;
      }
    }
  }
  t.valid = true;
}

Decision Planner::Tick(Valuation sigma_u, bool behaviour_complete) noexcept {
  return Step(run_, sigma_u, behaviour_complete);
}

Decision Planner::Step(PlannerState& st, Valuation sigma_u,
                       bool behaviour_complete) const noexcept {
  sigma_u &= mask_;
  const std::uint32_t n = num_states();
  Decision d;
  bool replan = false;
  const int previous = st.behaviour;
  if (!st.started) {
    std::fill(st.set.begin(), st.set.end(), 0);
    st.set[st.committed / 64] |= std::uint64_t{1} << (st.committed % 64);
    st.started = true;
    replan = true;
  } else {
    const bool changed = sigma_u != st.sigma_u;
    // A durative behaviour continues until complete or until σu changes.
    const bool following =
        st.last.status == PlanStatus::kOk || st.last.status == PlanStatus::kHolding;
    if (previous >= 0 && config_.durative[previous] && !behaviour_complete && !changed &&
        following) {
      d = st.last;
      d.status = PlanStatus::kHolding;
      d.replanned = false;
      d.stepped = false;
      d.new_instance = false;
      st.last = d;
      return d;
    }
    if (st.last.status == PlanStatus::kRejected) {
      d = st.last;
      d.replanned = false;
      d.stepped = false;
      d.new_instance = false;
      st.last = d;
      return d;
    }
    // Step the automaton with the letter of the period that ended: (σu then, behaviour
    // then). Holding still is no letter.
    if (previous >= 0) {
      const automata::Letter letter = LetterOf(st.sigma_u, previous);
      std::fill(next_set_.begin(), next_set_.end(), 0);
      bool committed_kept = false;
      const std::uint32_t committed_edge = first_edge_[st.committed] + st.last.edge;
      for (std::uint32_t q = 0; q < n; ++q) {
        if (!InSet(st.set, q)) continue;
        for (std::uint32_t e = first_edge_[q]; e < first_edge_[q + 1]; ++e) {
          if (!automata::Matches(edge_label_[e], letter)) continue;
          const std::uint32_t w = edge_dst_[e];
          next_set_[w / 64] |= std::uint64_t{1} << (w % 64);
          if (e == committed_edge && following) committed_kept = true;
        }
      }
      std::copy(next_set_.begin(), next_set_.end(), st.set.begin());
      d.stepped = true;
      d.letter_sigma_u = st.sigma_u;
      d.letter_behaviour = previous;
      if (committed_kept) {
        st.committed = edge_dst_[committed_edge];
      } else {
        replan = true;
      }
    }
    if (changed) replan = true;
  }
  d.num_states_in_set = 0;
  for (const std::uint64_t w : st.set) d.num_states_in_set += std::popcount(w);
  if (d.num_states_in_set == 0) {
    d.status = PlanStatus::kRejected;
    d.behaviour = config_.fallback;
    d.replanned = true;
    d.new_instance = d.behaviour >= 0;
    st.sigma_u = sigma_u;
    st.behaviour = -1;
    st.last = d;
    return d;
  }
  const Tables& t = TablesFor(sigma_u);
  // Commit to the state of the set with the shortest way to a target (ties: lowest id).
  if (replan || t.distance[st.committed] == kInf || !InSet(st.set, st.committed)) {
    std::uint32_t best = kNone, best_d = kInf;
    for (std::uint32_t q = 0; q < n; ++q) {
      if (!InSet(st.set, q)) continue;
      if (best == kNone || t.distance[q] < best_d) {
        best = q;
        best_d = t.distance[q];
      }
    }
    st.committed = best;
    replan = true;
  }
  d.replanned = replan;
  d.state = st.committed;
  d.distance = t.distance[st.committed];
  if (d.distance == kInf) {
    d.status = PlanStatus::kDeadlock;
    d.behaviour = config_.fallback;
    d.next_state = st.committed;
  } else {
    const Choice c = ChooseIn(t, st.committed, previous);
    d.behaviour = c.behaviour;
    d.edge = c.edge;
    d.next_state = c.next_state;
    d.status = PlanStatus::kOk;
  }
  // A new instance: another behaviour, or a durative one chosen again after it completed.
  d.new_instance =
      d.behaviour >= 0 && (d.behaviour != previous ||
                           (config_.durative[d.behaviour] && behaviour_complete && d.stepped));
  st.sigma_u = sigma_u;
  // The behaviour that runs now is the next letter's controllable part (the fallback
  // on deadlock; none when holding still).
  st.behaviour = d.behaviour;
  st.last = d;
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

automata::Cube Planner::MatchedCube(Valuation sigma_u, int behaviour, std::uint32_t state,
                                    std::uint32_t edge) const {
  if (state >= num_states() || first_edge_[state] + edge >= first_edge_[state + 1]) {
    throw std::invalid_argument("MatchedCube: state or edge out of range");
  }
  const automata::Letter letter = LetterOf(sigma_u & mask_, behaviour);
  for (const automata::Cube& c : edge_label_[first_edge_[state] + edge]) {
    if (((letter ^ c.value) & c.care) == 0) return c;
  }
  return automata::Cube{};
}

// The plan under a fixed σu, as Step follows it: from (state, current), the chosen
// edge and behaviour, until a (state, behaviour) pair comes back.
PlanWalk Planner::Walk(Valuation sigma_u, std::uint32_t state, int current) const {
  if (state >= num_states()) throw std::invalid_argument("Walk: state out of range");
  if (current < -1 || current >= static_cast<int>(config_.controllable.size()))
    throw std::invalid_argument("Walk: behaviour out of range");
  PlanWalk w;
  const Tables& t = TablesFor(sigma_u);
  const std::size_t nb = config_.controllable.size() + 1;
  std::vector<std::uint32_t> seen(static_cast<std::size_t>(num_states()) * nb, kNone);
  std::uint32_t q = state;
  int cur = current;
  while (t.distance[q] != kInf) {
    const std::size_t key = static_cast<std::size_t>(q) * nb + static_cast<std::size_t>(cur + 1);
    if (seen[key] != kNone) {
      w.loop_start = seen[key];
      return w;
    }
    seen[key] = static_cast<std::uint32_t>(w.steps.size());
    const Choice c = ChooseIn(t, q, cur);
    PlanStep step;
    step.state = q;
    step.edge = c.edge;
    step.next_state = c.next_state;
    step.behaviour = c.behaviour;
    step.cube = MatchedCube(sigma_u, c.behaviour, q, c.edge);
    w.steps.push_back(step);
    q = c.next_state;
    cur = c.behaviour;
  }
  // Unreachable while the tables are consistent: a min-distance edge keeps the
  // distance finite. An empty walk says "no lasso".
  w.steps.clear();
  w.loop_start = 0;
  return w;
}

Explanation Planner::Explain() const {
  Explanation x;
  for (std::uint32_t q = 0; q < num_states(); ++q) {
    if (InSet(run_.set, q)) x.state_set.push_back(q);
  }
  const automata::Automaton& a = config_.automaton;
  const Decision& d = run_.last;
  if (!run_.started) {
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
  // The plan: the walk Step follows from the committed state. Walking with the chosen
  // behaviour as the running one reproduces this decision as its first step (the
  // first edge of least cost that allows it is the chosen edge).
  const PlanWalk walk = Walk(run_.sigma_u, d.state, d.behaviour);
  for (const PlanStep& s : walk.steps) x.plan.push_back(s.state);
  if (!walk.steps.empty()) x.plan.push_back(walk.steps.back().next_state);
  x.plan_loop_start = walk.loop_start;
  if (first_edge_[d.state] + d.edge < first_edge_[d.state + 1] && d.behaviour >= 0) {
    const automata::Cube c = MatchedCube(run_.sigma_u, d.behaviour, d.state, d.edge);
    x.edge_label = automata::LabelToString(std::vector<automata::Cube>{c}, a.aps());
  }
  x.reason = std::string(d.status == PlanStatus::kHolding ? "holding " : "") + "behaviour " +
             x.behaviour + " takes edge " + std::to_string(d.state) + " -> " +
             std::to_string(d.next_state) + " [" + x.edge_label + "], " +
             std::to_string(d.distance) + " step(s) from an accepting state on a cycle" +
             (d.replanned ? " (replanned)" : "");
  return x;
}

}  // namespace rtlplan::task
