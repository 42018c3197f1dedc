#include "wdba.h"

#include <algorithm>
#include <map>

#include "bdd_automaton.h"
#include "rtlplan/automata/product.h"
#include "rtlplan/core/budget.h"
#include "scc.h"

namespace rtlplan::automata::detail {
namespace {

using Subset = std::vector<std::uint32_t>;

struct Powerset {
  std::vector<Subset> subsets;
  // Per subset: (region of the alphabet, successor subset index), regions disjoint and
  // covering every letter (the empty subset is the sink).
  std::vector<std::vector<std::pair<Bdd, std::uint32_t>>> succ;
};

std::optional<Powerset> Determinize(const BddAutomaton& a, std::size_t max_subsets) {
  BddManager& m = *a.m;
  Powerset p;
  std::map<Subset, std::uint32_t> ids;
  auto id = [&](Subset s) {
    auto [it, fresh] = ids.emplace(s, static_cast<std::uint32_t>(p.subsets.size()));
    if (fresh) {
      p.subsets.push_back(std::move(s));
      p.succ.emplace_back();
    }
    return it->second;
  };
  id({a.initial});
  for (std::size_t i = 0; i < p.subsets.size(); ++i) {
    if (p.subsets.size() > max_subsets) return std::nullopt;
    // Split the alphabet into regions with the same set of successors.
    std::vector<std::pair<Bdd, Subset>> regions{{kBddTrue, {}}};
    const Subset current = p.subsets[i];
    for (std::uint32_t q : current) {
      for (const BEdge& e : a.out[q]) {
        std::vector<std::pair<Bdd, Subset>> next;
        ChargeWork(regions.size() * (1 + current.size()));
        for (auto& [r, dsts] : regions) {
          const Bdd in = m.And(r, e.label), out = m.Diff(r, e.label);
          if (in != kBddFalse) {
            Subset d = dsts;
            if (std::find(d.begin(), d.end(), e.dst) == d.end()) {
              d.insert(std::upper_bound(d.begin(), d.end(), e.dst), e.dst);
            }
            next.emplace_back(in, std::move(d));
          }
          if (out != kBddFalse) next.emplace_back(out, dsts);
        }
        regions = std::move(next);
        if (regions.size() > 4096) return std::nullopt;
      }
    }
    // Regions leading to the same subset are joined.
    std::map<Subset, Bdd> joined;
    for (auto& [r, dsts] : regions) {
      auto [it, fresh] = joined.emplace(dsts, r);
      if (!fresh) it->second = m.Or(it->second, r);
    }
    for (auto& [dsts, r] : joined) {
      const std::uint32_t d = id(dsts);
      p.succ[i].emplace_back(r, d);
    }
  }
  return p;
}

}  // namespace

std::optional<Automaton> MinimizeObligation(const Automaton& sba,
                                            const std::function<bool(const Automaton&)>& within,
                                            bool known_obligation, std::size_t max_subsets) {
  if (!sba.state_based() || sba.num_states() == 0) return std::nullopt;
  BddManager m;
  const BddAutomaton a = FromAutomaton(sba, m);
  std::optional<Powerset> maybe = Determinize(a, max_subsets);
  if (!maybe) return std::nullopt;
  const Powerset& p = *maybe;
  const std::uint32_t n = static_cast<std::uint32_t>(p.subsets.size());

  // Accepting SCCs of the powerset: those whose product with the original automaton
  // holds a cycle through an accepting state.
  const SccResult s = ComputeSccs(n, [&](std::uint32_t v, auto&& visit) {
    for (const auto& [r, d] : p.succ[v]) visit(d);
  });
  std::vector<std::vector<std::uint32_t>> members(s.count);
  for (std::uint32_t v = 0; v < n; ++v) members[s.component[v]].push_back(v);
  std::vector<char> cyclic(s.count, 0), accepting(s.count, 0);
  for (std::uint32_t c = 0; c < s.count; ++c) {
    for (std::uint32_t v : members[c]) {
      for (const auto& [r, d] : p.succ[v]) {
        if (s.component[d] == c) cyclic[c] = 1;
      }
    }
    if (!cyclic[c]) continue;
    // Pairs (q, S) with q in S, S in the SCC.
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> pid;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
    for (std::uint32_t v : members[c]) {
      for (std::uint32_t q : p.subsets[v]) {
        pid.emplace(std::make_pair(q, v), static_cast<std::uint32_t>(pairs.size()));
        pairs.emplace_back(q, v);
      }
    }
    std::vector<std::vector<std::uint32_t>> succ(pairs.size());
    for (std::uint32_t k = 0; k < pairs.size(); ++k) {
      const auto [q, v] = pairs[k];
      for (const auto& [r, d] : p.succ[v]) {
        if (s.component[d] != c) continue;
        for (const BEdge& e : a.out[q]) {
          if (m.And(e.label, r) == kBddFalse) continue;
          auto it = pid.find({e.dst, d});
          if (it != pid.end()) succ[k].push_back(it->second);
        }
      }
    }
    const SccResult ps =
        ComputeSccs(static_cast<std::uint32_t>(pairs.size()), [&](std::uint32_t k, auto&& visit) {
          for (std::uint32_t w : succ[k]) visit(w);
        });
    for (std::uint32_t k = 0; k < pairs.size() && !accepting[c]; ++k) {
      if (!a.accepting[pairs[k].first]) continue;
      for (std::uint32_t w : succ[k]) {
        if (ps.component[w] == ps.component[k]) {
          accepting[c] = 1;
          break;
        }
      }
    }
  }

  // Löding's normalisation: colours decrease along the SCC order, even = accepting.
  std::vector<int> color(s.count, 0);
  const int top = 2 * static_cast<int>(s.count) + 1;
  for (std::uint32_t c = 0; c < s.count; ++c) {  // successors come first
    int low = top;
    for (std::uint32_t v : members[c]) {
      for (const auto& [r, d] : p.succ[v]) {
        if (s.component[d] != c) low = std::min(low, color[s.component[d]]);
      }
    }
    if (!cyclic[c]) {
      color[c] = low;
    } else if (accepting[c]) {
      color[c] = low % 2 == 0 ? low : low - 1;
    } else {
      color[c] = low % 2 != 0 ? low : low - 1;
    }
  }
  std::vector<char> final_state(n);
  for (std::uint32_t v = 0; v < n; ++v) final_state[v] = color[s.component[v]] % 2 == 0;

  // Moore minimisation: classes split by the classes their regions lead to.
  std::vector<std::uint32_t> cls(n);
  for (std::uint32_t v = 0; v < n; ++v) cls[v] = final_state[v] ? 1 : 0;
  std::uint32_t num_classes = 0;
  while (true) {
    std::map<std::pair<std::uint32_t, std::vector<std::pair<std::uint32_t, Bdd>>>, std::uint32_t>
        sig;
    std::vector<std::uint32_t> next(n);
    for (std::uint32_t v = 0; v < n; ++v) {
      std::map<std::uint32_t, Bdd> by_class;
      for (const auto& [r, d] : p.succ[v]) {
        auto [it, fresh] = by_class.emplace(cls[d], r);
        if (!fresh) it->second = m.Or(it->second, r);
      }
      std::vector<std::pair<std::uint32_t, Bdd>> key(by_class.begin(), by_class.end());
      auto [it, fresh] = sig.emplace(std::make_pair(cls[v], std::move(key)),
                                     static_cast<std::uint32_t>(sig.size()));
      next[v] = it->second;
    }
    const std::uint32_t count = static_cast<std::uint32_t>(sig.size());
    cls = std::move(next);
    if (count == num_classes) break;
    num_classes = count;
  }

  // The quotient, complete (the empty subset's class is the sink).
  BddAutomaton q;
  q.m = &m;
  q.aps = a.aps;
  q.state_based = true;
  q.num_acc = 1;
  q.out.resize(num_classes);
  q.accepting.assign(num_classes, false);
  std::vector<char> done(num_classes, 0);
  for (std::uint32_t v = 0; v < n; ++v) {
    const std::uint32_t c = cls[v];
    if (done[c]) continue;
    done[c] = 1;
    q.accepting[c] = final_state[v];
    for (const auto& [r, d] : p.succ[v]) q.out[c].push_back({cls[d], r, 0});
  }
  q.initial = cls[0];
  MergeParallelEdges(q);

  // Weak: every SCC of the quotient is all accepting or all rejecting.
  const SccResult qs = ComputeSccs(q.num_states(), [&](std::uint32_t v, auto&& visit) {
    for (const BEdge& e : q.out[v]) visit(e.dst);
  });
  std::vector<int> scc_acc(qs.count, -1);
  for (std::uint32_t v = 0; v < q.num_states(); ++v) {
    bool in_cycle = false;
    for (const BEdge& e : q.out[v]) in_cycle = in_cycle || qs.component[e.dst] == qs.component[v];
    if (!in_cycle) continue;
    int& sa = scc_acc[qs.component[v]];
    const int here = q.accepting[v] ? 1 : 0;
    if (sa >= 0 && sa != here) return std::nullopt;
    sa = here;
  }

  // Exact check, unless φ is known to be an obligation: L(min) ⊆ L(φ) and L(φ) ⊆ L(min),
  // with min's complement being the same complete weak automaton with acceptance flipped.
  if (!known_obligation) {
    BddAutomaton flipped = q;
    for (std::uint32_t v = 0; v < flipped.num_states(); ++v) {
      flipped.accepting[v] = !q.accepting[v];
    }
    if (!IsEmpty(Product(sba, ToAutomaton(flipped)))) return std::nullopt;
    if (!within(ToAutomaton(q))) return std::nullopt;
  }

  BddAutomaton pruned = q;
  PruneUseless(pruned);
  return ToAutomaton(pruned);
}

}  // namespace rtlplan::automata::detail
