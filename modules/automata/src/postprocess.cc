// Postprocessing passes on the BDD-labelled form (see bdd_automaton.h).
#include <algorithm>
#include <map>

#include "bdd_automaton.h"
#include "rtlplan/core/budget.h"
#include "scc.h"

namespace rtlplan::automata::detail {
namespace {

SccResult Sccs(const BddAutomaton& a) {
  return ComputeSccs(a.num_states(), [&](std::uint32_t v, auto&& visit) {
    for (const BEdge& e : a.out[v]) visit(e.dst);
  });
}

// Whether each SCC holds an accepting cycle.
std::vector<char> AcceptingSccs(const BddAutomaton& a, const SccResult& s) {
  std::vector<AccMarks> marks(s.count, 0);
  std::vector<char> cyclic(s.count, 0), has_acc_state(s.count, 0);
  for (std::uint32_t q = 0; q < a.num_states(); ++q) {
    const std::uint32_t c = s.component[q];
    if (a.state_based && a.accepting[q]) has_acc_state[c] = 1;
    for (const BEdge& e : a.out[q]) {
      if (s.component[e.dst] == c) {
        cyclic[c] = 1;
        marks[c] |= e.acc;
      }
    }
  }
  std::vector<char> acc(s.count, 0);
  for (std::uint32_t c = 0; c < s.count; ++c) {
    acc[c] = cyclic[c] &&
             (a.state_based ? has_acc_state[c] != 0 : (marks[c] & a.all_marks()) == a.all_marks());
  }
  return acc;
}

// Keeps the states flagged in `keep` (renumbered in order), dropping edges to others.
void KeepStates(BddAutomaton& a, const std::vector<char>& keep) {
  std::vector<std::uint32_t> renumber(a.num_states(), 0xffffffffu);
  std::uint32_t n = 0;
  for (std::uint32_t q = 0; q < a.num_states(); ++q) {
    if (keep[q]) renumber[q] = n++;
  }
  std::vector<std::vector<BEdge>> out(n);
  std::vector<bool> accepting(n, false);
  for (std::uint32_t q = 0; q < a.num_states(); ++q) {
    if (!keep[q]) continue;
    for (const BEdge& e : a.out[q]) {
      if (keep[e.dst]) out[renumber[q]].push_back({renumber[e.dst], e.label, e.acc});
    }
    if (a.state_based) accepting[renumber[q]] = a.accepting[q];
  }
  a.out = std::move(out);
  a.accepting = std::move(accepting);
  a.initial = renumber[a.initial];
}

}  // namespace

void MergeParallelEdges(BddAutomaton& a) {
  for (auto& edges : a.out) {
    std::vector<BEdge> merged;
    for (const BEdge& e : edges) {
      ChargeWork(1 + merged.size());  // the scan below
      if (e.label == kBddFalse) continue;
      const AccMarks acc = a.state_based ? 0 : e.acc;
      auto it = std::find_if(merged.begin(), merged.end(),
                             [&](const BEdge& m) { return m.dst == e.dst && m.acc == acc; });
      if (it == merged.end()) {
        merged.push_back({e.dst, e.label, acc});
      } else {
        it->label = a.m->Or(it->label, e.label);
      }
    }
    edges = std::move(merged);
  }
}

void PruneUseless(BddAutomaton& a) {
  if (a.num_states() == 0) return;
  ChargeWork(a.num_states() + a.num_edges());  // the SCCs and the passes over the edges
  MergeParallelEdges(a);
  // Reachable states.
  std::vector<char> reach(a.num_states(), 0);
  std::vector<std::uint32_t> stack{a.initial};
  reach[a.initial] = 1;
  while (!stack.empty()) {
    const std::uint32_t q = stack.back();
    stack.pop_back();
    for (const BEdge& e : a.out[q]) {
      if (!reach[e.dst]) {
        reach[e.dst] = 1;
        stack.push_back(e.dst);
      }
    }
  }
  KeepStates(a, reach);

  // States that can reach an accepting SCC (components come in reverse topological order).
  const SccResult s = Sccs(a);
  const std::vector<char> acc = AcceptingSccs(a, s);
  std::vector<std::vector<std::uint32_t>> members(s.count);
  for (std::uint32_t q = 0; q < a.num_states(); ++q) members[s.component[q]].push_back(q);
  std::vector<char> useful_scc(s.count, 0);
  for (std::uint32_t c = 0; c < s.count; ++c) {
    useful_scc[c] = acc[c];
    for (std::uint32_t q : members[c]) {
      for (const BEdge& e : a.out[q]) {
        if (s.component[e.dst] != c && useful_scc[s.component[e.dst]]) useful_scc[c] = 1;
      }
    }
  }
  if (!useful_scc[s.component[a.initial]]) {
    // Empty language: one state, no edges.
    a.out.assign(1, {});
    a.accepting.assign(1, false);
    a.initial = 0;
    return;
  }
  std::vector<char> keep(a.num_states(), 0);
  for (std::uint32_t q = 0; q < a.num_states(); ++q) keep[q] = useful_scc[s.component[q]];

  // Acceptance that cannot matter: edges between SCCs take all marks or none (as the
  // automaton asks), edges of rejecting SCCs none; states outside accepting cycles are
  // not accepting.
  for (std::uint32_t q = 0; q < a.num_states(); ++q) {
    const std::uint32_t c = s.component[q];
    for (BEdge& e : a.out[q]) {
      if (s.component[e.dst] != c) {
        e.acc = a.marks_between_sccs ? a.all_marks() : 0;
      } else if (!acc[c]) {
        e.acc = 0;
      }
    }
    if (a.state_based && !acc[c]) a.accepting[q] = false;
  }
  KeepStates(a, keep);
  MergeParallelEdges(a);
}

namespace {

// Simulation is skipped on larger automata (the result stays correct, only larger).
constexpr std::uint32_t kMaxSimulationStates = 2000;

// A direct simulation preorder as a partition and an order of its classes: class b
// simulates class a when leq[a][b]. Forward: b can match every step a takes (same
// letter, at least the marks, to a state simulating a's); backward: the same for the
// steps into a state, and the initial state is simulated only by the initial state.
struct Simulation {
  std::vector<std::uint32_t> cls;      // per state
  std::vector<std::vector<char>> leq;  // per class pair
  std::uint32_t count() const { return static_cast<std::uint32_t>(leq.size()); }
};

// The greatest simulation: starting from "every state simulates every state with the
// same or a stronger flag", a pair (i, j) goes when some step of i has a letter that no
// step of j matches (to a state related to the destination of i's step, with at least
// its marks), until a whole pass removes nothing. The labels j offers for a destination
// and marks are cached per pass; every BDD here is over the letters only.
Simulation ComputeSimulation(const BddAutomaton& a, bool backward) {
  BddManager& m = *a.m;
  const std::uint32_t n = a.num_states();
  struct Step {
    std::uint32_t to;
    Bdd label;
    AccMarks acc;
  };
  std::vector<std::vector<Step>> steps(n);
  for (std::uint32_t q = 0; q < n; ++q) {
    for (const BEdge& e : a.out[q]) {
      const AccMarks acc = a.state_based ? 0 : e.acc;
      if (backward) {
        steps[e.dst].push_back({q, e.label, acc});
      } else {
        steps[q].push_back({e.dst, e.label, acc});
      }
    }
  }
  // Flags a simulating state must have too: acceptance (state-based), being initial
  // (backward).
  std::vector<unsigned> flag(n, 0);
  for (std::uint32_t q = 0; q < n; ++q) {
    if (a.state_based && a.accepting[q]) flag[q] |= 1;
    if (backward && q == a.initial) flag[q] |= 2;
  }
  // rel[i * n + j]: j simulates i. A state simulating another reads every letter it reads.
  std::vector<Bdd> reads(n, kBddFalse);
  for (std::uint32_t q = 0; q < n; ++q) {
    for (const Step& st : steps[q]) reads[q] = m.Or(reads[q], st.label);
  }
  std::vector<char> rel(std::size_t{n} * n, 0);
  for (std::uint32_t i = 0; i < n; ++i) {
    ChargeWork(n);
    for (std::uint32_t j = 0; j < n; ++j) {
      rel[std::size_t{i} * n + j] = (flag[i] & ~flag[j]) == 0 && m.Implies(reads[i], reads[j]);
    }
  }
  // cover(j, t, marks): the letters with which j steps to a state simulating t with at
  // least these marks; cached per (j, t) for the last marks asked, within a pass.
  struct Cover {
    unsigned pass = 0;
    AccMarks acc = 0;
    Bdd letters = kBddFalse;
  };
  std::vector<Cover> cover(std::size_t{n} * n);
  unsigned pass = 0;
  auto covering = [&](std::uint32_t j, std::uint32_t t, AccMarks acc) {
    Cover& c = cover[std::size_t{j} * n + t];
    if (c.pass == pass && c.acc == acc) return c.letters;
    Bdd l = kBddFalse;
    const char* row = &rel[std::size_t{t} * n];
    ChargeWork(steps[j].size());
    for (const Step& f : steps[j]) {
      if (row[f.to] && (acc & ~f.acc) == 0) l = m.Or(l, f.label);
    }
    c = {pass, acc, l};
    return l;
  };
  // A pair needs checking again only when the row of one of its first state's
  // successors changed in the previous pass (its covers may have been larger then).
  std::vector<char> dirty(n, 1), dirty_next(n, 0);
  bool changed = true;
  while (changed) {
    changed = false;
    ++pass;
    for (std::uint32_t i = 0; i < n; ++i) {
      bool recheck = false;
      for (const Step& e : steps[i]) recheck = recheck || dirty[e.to];
      if (!recheck) continue;
      ChargeWork(n);
      for (std::uint32_t j = 0; j < n; ++j) {
        char& r = rel[std::size_t{i} * n + j];
        if (i == j || !r) continue;
        ChargeWork(steps[i].size());
        for (const Step& e : steps[i]) {
          if (!m.Implies(e.label, covering(j, e.to, e.acc))) {
            r = 0;
            changed = true;
            dirty_next[i] = 1;
            break;
          }
        }
      }
    }
    dirty.swap(dirty_next);
    std::fill(dirty_next.begin(), dirty_next.end(), 0);
  }
  // Classes of mutually simulating states, numbered by their first state.
  Simulation sim;
  sim.cls.assign(n, 0);
  std::vector<std::uint32_t> rep;
  for (std::uint32_t i = 0; i < n; ++i) {
    std::uint32_t c = static_cast<std::uint32_t>(rep.size());
    for (std::uint32_t x = 0; x < rep.size(); ++x) {
      if (rel[std::size_t{i} * n + rep[x]] && rel[std::size_t{rep[x]} * n + i]) {
        c = x;
        break;
      }
    }
    if (c == rep.size()) rep.push_back(i);
    sim.cls[i] = c;
  }
  sim.leq.assign(rep.size(), std::vector<char>(rep.size(), 0));
  for (std::size_t x = 0; x < rep.size(); ++x) {
    for (std::size_t y = 0; y < rep.size(); ++y)
      sim.leq[x][y] = rel[std::size_t{rep[x]} * n + rep[y]];
  }
  return sim;
}

// Quotient by forward simulation equivalence, and removal of the letters an edge
// shares with a sibling that leads to a strictly simulating state with at least its
// marks ("little brothers"). Returns whether the automaton changed.
bool ForwardReduce(BddAutomaton& a) {
  const Simulation sim = ComputeSimulation(a, false);
  const std::uint32_t c = sim.count();
  BddManager& m = *a.m;
  std::vector<std::vector<BEdge>> out(c);
  std::vector<bool> accepting(c, false);
  std::vector<char> done(c, 0);
  for (std::uint32_t q = 0; q < a.num_states(); ++q) {
    const std::uint32_t x = sim.cls[q];
    if (done[x]) continue;
    done[x] = 1;
    if (a.state_based) accepting[x] = a.accepting[q];
    for (const BEdge& e : a.out[q]) out[x].push_back({sim.cls[e.dst], e.label, e.acc});
  }
  const std::size_t edges_before = a.num_edges();
  bool trimmed = false;
  for (auto& edges : out) {
    ChargeWork(edges.size() * edges.size());
    for (BEdge& small : edges) {
      for (const BEdge& big : edges) {
        if (&small == &big || small.label == kBddFalse || big.label == kBddFalse) continue;
        if (!a.state_based && (small.acc & ~big.acc) != 0) continue;
        const bool dominated = small.dst != big.dst ? sim.leq[small.dst][big.dst] != 0
                                                    : (!a.state_based && small.acc != big.acc);
        if (!dominated) continue;
        const Bdd reduced = m.Diff(small.label, big.label);
        if (reduced != small.label) {
          small.label = reduced;
          trimmed = true;
        }
      }
    }
  }
  const bool merged = c < a.num_states();
  a.out = std::move(out);
  a.accepting = std::move(accepting);
  a.initial = sim.cls[a.initial];
  MergeParallelEdges(a);
  return merged || trimmed || a.num_edges() != edges_before;
}

// Quotient by backward simulation equivalence (states with the same pasts merge, and the
// merged state keeps the steps of all of them), and removal of the letters an edge shares
// with an edge into the same state from a strictly backward-simulating source with at
// least its marks (Clemente and Mayr's pruning with the backward relation).
bool BackwardReduce(BddAutomaton& a, bool prune) {
  const Simulation sim = ComputeSimulation(a, true);
  const std::uint32_t c = sim.count();
  BddManager& m = *a.m;
  std::vector<std::vector<BEdge>> out(c);
  std::vector<bool> accepting(c, false);
  for (std::uint32_t q = 0; q < a.num_states(); ++q) {
    const std::uint32_t x = sim.cls[q];
    if (a.state_based) accepting[x] = a.accepting[q];
    for (const BEdge& e : a.out[q]) out[x].push_back({sim.cls[e.dst], e.label, e.acc});
  }
  const bool merged = c < a.num_states();
  const std::size_t edges_before = a.num_edges();
  a.out = std::move(out);
  a.accepting = std::move(accepting);
  a.initial = sim.cls[a.initial];
  MergeParallelEdges(a);
  // Edges into each state, by source.
  std::vector<std::vector<std::pair<std::uint32_t, std::size_t>>> into(c);
  for (std::uint32_t p = 0; p < c; ++p) {
    for (std::size_t i = 0; i < a.out[p].size(); ++i) into[a.out[p][i].dst].emplace_back(p, i);
  }
  bool trimmed = false;
  for (const auto& edges : into) {
    if (!prune) break;
    ChargeWork(edges.size() * edges.size());
    for (const auto& [ps, xs] : edges) {
      for (const auto& [pb, xb] : edges) {
        if (ps == pb || !sim.leq[ps][pb]) continue;
        BEdge& small = a.out[ps][xs];
        const BEdge& big = a.out[pb][xb];
        if (small.label == kBddFalse || big.label == kBddFalse) continue;
        if (!a.state_based && (small.acc & ~big.acc) != 0) continue;
        const Bdd reduced = m.Diff(small.label, big.label);
        if (reduced != small.label) {
          small.label = reduced;
          trimmed = true;
        }
      }
    }
  }
  if (trimmed) MergeParallelEdges(a);
  return merged || trimmed || a.num_edges() != edges_before;
}

}  // namespace

void SimulationReduce(BddAutomaton& a, bool prune_backward) {
  PruneUseless(a);
  // Quotients by both relations and forward pruning until nothing changes, then one
  // round of backward pruning: pruning early makes states that would merge unequal.
  for (int round = 0; round < 8; ++round) {
    if (a.num_states() <= 1 || a.num_states() > kMaxSimulationStates) return;
    bool changed = ForwardReduce(a);
    PruneUseless(a);
    if (a.num_states() > 1) changed = BackwardReduce(a, false) || changed;
    PruneUseless(a);
    if (!changed) break;
  }
  if (!prune_backward || a.num_states() <= 1 || a.num_states() > kMaxSimulationStates) return;
  if (BackwardReduce(a, true)) {
    PruneUseless(a);
    ForwardReduce(a);
    PruneUseless(a);
  }
}

namespace {

// Within an SCC, a mark on every edge leaving a state may be put on every edge
// entering it, and conversely: a run that cycles through the state infinitely often
// takes both kinds of edge infinitely often. More marks mean more level skipping.
void PropagateMarks(BddAutomaton& a, const SccResult& s) {
  const std::uint32_t n = a.num_states();
  bool changed = true;
  while (changed) {
    changed = false;
    std::vector<AccMarks> common_out(n, ~AccMarks{0}), common_in(n, ~AccMarks{0});
    std::vector<char> has_out(n, 0), has_in(n, 0);
    for (std::uint32_t q = 0; q < n; ++q) {
      for (const BEdge& e : a.out[q]) {
        if (s.component[e.dst] != s.component[q]) continue;
        common_out[q] &= e.acc;
        common_in[e.dst] &= e.acc;
        has_out[q] = has_in[e.dst] = 1;
      }
    }
    for (std::uint32_t q = 0; q < n; ++q) {
      for (BEdge& e : a.out[q]) {
        if (s.component[e.dst] != s.component[q]) continue;
        AccMarks m = e.acc;
        if (has_out[e.dst]) m |= common_out[e.dst];
        if (has_in[q]) m |= common_in[q];
        if (m != e.acc) {
          e.acc = m;
          changed = true;
        }
      }
    }
  }
}

}  // namespace

namespace {

// Within an SCC, a set whose edges include every edge of another set is implied
// by it (visiting the smaller infinitely often visits the larger): put it on all
// of the SCC's edges so that degeneralization never waits for it.
void DropImpliedSets(BddAutomaton& a, const SccResult& s) {
  const int k = a.num_acc;
  if (k < 2) return;
  std::vector<std::vector<std::pair<std::uint32_t, std::size_t>>> edges(s.count);
  for (std::uint32_t q = 0; q < a.num_states(); ++q) {
    for (std::size_t i = 0; i < a.out[q].size(); ++i) {
      if (s.component[a.out[q][i].dst] == s.component[q]) edges[s.component[q]].emplace_back(q, i);
    }
  }
  for (std::uint32_t c = 0; c < s.count; ++c) {
    ChargeWork(static_cast<std::uint64_t>(k) * k * (1 + edges[c].size()));
    for (int j = 0; j < k; ++j) {
      for (int i = 0; i < k; ++i) {
        if (i == j) continue;
        bool used = false, implied = true;
        for (const auto& [q, x] : edges[c]) {
          const AccMarks m = a.out[q][x].acc;
          if ((m >> i) & 1) {
            used = true;
            if (((m >> j) & 1) == 0) implied = false;
          }
        }
        if (!used || !implied) continue;
        for (const auto& [q, x] : edges[c]) a.out[q][x].acc |= AccMarks{1} << j;
        break;
      }
    }
  }
}

}  // namespace

BddAutomaton Degeneralize(const BddAutomaton& input, const DegeneralizeOptions& options) {
  BddAutomaton a = input;
  DropImpliedSets(a, Sccs(a));
  const SccResult s = Sccs(a);
  if (options.propagate_marks) PropagateMarks(a, s);
  // Renumber the sets of the edges inside SCCs: level i waits for set order[i].
  const std::vector<int>& order = options.order;
  for (std::uint32_t q = 0; q < a.num_states() && !order.empty(); ++q) {
    for (BEdge& e : a.out[q]) {
      if (s.component[e.dst] != s.component[q]) continue;
      AccMarks m = 0;
      for (std::size_t i = 0; i < order.size(); ++i) {
        if ((e.acc >> order[i]) & 1) m |= AccMarks{1} << i;
      }
      e.acc = m;
    }
  }
  BddAutomaton out;
  out.m = a.m;
  out.aps = a.aps;
  out.state_based = true;
  out.num_acc = 1;
  const int k = a.num_acc;
  const std::vector<char> acc_scc = AcceptingSccs(a, s);

  // New states are (q, level); level k marks the accepting copy.
  std::map<std::pair<std::uint32_t, int>, std::uint32_t> ids;
  std::vector<std::pair<std::uint32_t, int>> keys;
  std::vector<int> first_level(a.num_states(), -1);  // the level cache
  auto get = [&](std::uint32_t q, int level) {
    auto [it, fresh] =
        ids.emplace(std::make_pair(q, level), static_cast<std::uint32_t>(keys.size()));
    if (fresh) {
      keys.emplace_back(q, level);
      out.out.emplace_back();
      out.accepting.push_back(acc_scc[s.component[q]] && (k == 0 || level == k));
      if (first_level[q] < 0) first_level[q] = level;
    }
    return it->second;
  };
  // Entering an accepting SCC: the level that state was first made with, else the
  // accepting copy (a finite number of extra accepting visits changes nothing).
  auto entry_level = [&](std::uint32_t q) {
    if (!acc_scc[s.component[q]]) return 0;
    if (k == 0) return 0;
    if (options.use_level_cache && first_level[q] >= 0) return first_level[q];
    return options.enter_accepting ? k : 0;
  };
  out.initial = get(a.initial, entry_level(a.initial));
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const auto [q, level] = keys[i];
    const std::uint32_t c = s.component[q];
    ChargeWork(1 + a.out[q].size());
    for (const BEdge& e : a.out[q]) {
      int target;
      if (s.component[e.dst] != c || !acc_scc[c]) {
        target = entry_level(e.dst);
      } else if (k == 0) {
        target = 0;
      } else {
        int j = level == k ? 0 : level;
        while (j < k && ((e.acc >> j) & 1)) ++j;
        target = j;
      }
      const std::uint32_t d = get(e.dst, target);
      out.out[i].push_back({d, e.label, 0});
    }
  }
  MergeParallelEdges(out);
  return out;
}

Automaton ToAutomaton(const BddAutomaton& a) {
  Automaton out(a.aps, a.state_based, a.state_based ? 1 : a.num_acc);
  for (std::uint32_t q = 0; q < a.num_states(); ++q) out.AddState();
  if (a.num_states() > 0) out.SetInitial(a.initial);
  for (std::uint32_t q = 0; q < a.num_states(); ++q) {
    if (a.state_based && a.accepting[q]) out.SetAccepting(q);
    for (const BEdge& e : a.out[q]) {
      ChargeWork();
      if (e.label == kBddFalse) continue;
      out.AddEdge(q, e.dst, a.m->Isop(e.label), a.state_based ? 0 : e.acc);
    }
  }
  return out;
}

BddAutomaton FromAutomaton(const Automaton& a, BddManager& m) {
  BddAutomaton out;
  out.m = &m;
  out.aps = a.aps();
  out.state_based = a.state_based();
  out.num_acc = a.state_based() ? 1 : a.num_acc_sets();
  out.initial = a.initial();
  out.out.resize(a.num_states());
  out.accepting.resize(a.num_states(), false);
  for (std::uint32_t q = 0; q < a.num_states(); ++q) {
    if (a.state_based()) out.accepting[q] = a.is_accepting(q);
    for (const Edge& e : a.out(q)) {
      ChargeWork(1 + e.label.size());
      const Bdd l = m.FromCubes(e.label);
      out.out[q].push_back({e.dst, l, e.acc});
    }
  }
  return out;
}

}  // namespace rtlplan::automata::detail
