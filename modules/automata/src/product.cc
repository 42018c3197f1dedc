#include "rtlplan/automata/product.h"

#include <algorithm>
#include <deque>
#include <map>
#include <stdexcept>

#include "scc.h"

namespace rtlplan::automata {
namespace {

// Re-expresses a cube over `from` propositions in terms of `to` indices.
Cube Remap(const Cube& c, const std::vector<int>& map) {
  Cube r;
  for (std::size_t v = 0; v < map.size(); ++v) {
    if ((c.care >> v) & 1) {
      r.care |= std::uint64_t{1} << map[v];
      if ((c.value >> v) & 1) r.value |= std::uint64_t{1} << map[v];
    }
  }
  return r;
}

// Conjunction of two cubes, or nothing when they clash.
std::optional<Cube> Meet(const Cube& x, const Cube& y) {
  const std::uint64_t both = x.care & y.care;
  if (((x.value ^ y.value) & both) != 0) return std::nullopt;
  return Cube{x.care | y.care, x.value | y.value};
}

AccMarks EdgeMarks(const Automaton& a, std::uint32_t q, const Edge& e) {
  return a.state_based() ? (a.is_accepting(q) ? 1u : 0u) : e.acc;
}

int Sets(const Automaton& a) { return a.state_based() ? 1 : a.num_acc_sets(); }

}  // namespace

Automaton Product(const Automaton& a, const Automaton& b) {
  std::vector<std::string> aps = a.aps();
  for (const std::string& p : b.aps()) {
    if (std::find(aps.begin(), aps.end(), p) == aps.end()) aps.push_back(p);
  }
  if (aps.size() > 64) throw std::invalid_argument("Product: more than 64 propositions");
  const int sets = Sets(a) + Sets(b);
  if (sets > 32) throw std::invalid_argument("Product: more than 32 acceptance sets");
  std::vector<int> map_a(a.aps().size()), map_b(b.aps().size());
  for (std::size_t i = 0; i < a.aps().size(); ++i) map_a[i] = static_cast<int>(i);
  for (std::size_t i = 0; i < b.aps().size(); ++i) {
    map_b[i] = static_cast<int>(std::find(aps.begin(), aps.end(), b.aps()[i]) - aps.begin());
  }
  Automaton p(aps, false, sets);
  if (a.num_states() == 0 || b.num_states() == 0) {
    p.AddState();
    return p;
  }
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> ids;
  std::deque<std::pair<std::uint32_t, std::uint32_t>> queue;
  auto id = [&](std::uint32_t x, std::uint32_t y) {
    auto [it, fresh] = ids.emplace(std::make_pair(x, y), p.num_states());
    if (fresh) {
      p.AddState(std::to_string(x) + "," + std::to_string(y));
      queue.emplace_back(x, y);
    }
    return it->second;
  };
  p.SetInitial(id(a.initial(), b.initial()));
  while (!queue.empty()) {
    const auto [x, y] = queue.front();
    queue.pop_front();
    const std::uint32_t src = ids.at({x, y});
    for (const Edge& ea : a.out(x)) {
      for (const Edge& eb : b.out(y)) {
        std::vector<Cube> label;
        for (const Cube& ca : ea.label) {
          for (const Cube& cb : eb.label) {
            if (auto m = Meet(Remap(ca, map_a), Remap(cb, map_b))) label.push_back(*m);
          }
        }
        if (label.empty()) continue;
        const AccMarks acc = EdgeMarks(a, x, ea) | (EdgeMarks(b, y, eb) << Sets(a));
        const std::uint32_t dst = id(ea.dst, eb.dst);
        p.AddEdge(src, dst, std::move(label), acc);
      }
    }
  }
  return p;
}

logic::LassoWord AcceptingRun::Word(const std::vector<std::string>& aps) const {
  logic::LassoWord w;
  w.aps = aps;
  w.prefix = prefix_letters;
  w.cycle = cycle_letters;
  return w;
}

std::optional<AcceptingRun> FindAcceptingRun(const Automaton& a) {
  const std::uint32_t n = a.num_states();
  if (n == 0) return std::nullopt;
  const AccMarks all = a.state_based()          ? 1u
                       : a.num_acc_sets() >= 32 ? ~AccMarks{0}
                                                : ((AccMarks{1} << a.num_acc_sets()) - 1);
  auto live = [&](const Edge& e) { return !e.label.empty(); };
  const SccResult s = ComputeSccs(n, [&](std::uint32_t v, auto&& visit) {
    for (const Edge& e : a.out(v)) {
      if (live(e)) visit(e.dst);
    }
  });
  // Reachable states, with BFS parents for the prefix.
  std::vector<std::int64_t> parent(n, -1);
  std::vector<const Edge*> via(n, nullptr);
  std::vector<char> reached(n, 0);
  std::deque<std::uint32_t> queue{a.initial()};
  reached[a.initial()] = 1;
  std::vector<std::uint32_t> order;
  while (!queue.empty()) {
    const std::uint32_t q = queue.front();
    queue.pop_front();
    order.push_back(q);
    for (const Edge& e : a.out(q)) {
      if (live(e) && !reached[e.dst]) {
        reached[e.dst] = 1;
        parent[e.dst] = q;
        via[e.dst] = &e;
        queue.push_back(e.dst);
      }
    }
  }
  std::vector<AccMarks> marks(s.count, 0);
  std::vector<char> cyclic(s.count, 0);
  for (std::uint32_t q = 0; q < n; ++q) {
    for (const Edge& e : a.out(q)) {
      if (!live(e) || s.component[e.dst] != s.component[q]) continue;
      cyclic[s.component[q]] = 1;
      marks[s.component[q]] |= EdgeMarks(a, q, e);
    }
  }
  // The first reached state (in BFS order) of an accepting SCC.
  std::int64_t entry = -1;
  for (std::uint32_t q : order) {
    const std::uint32_t c = s.component[q];
    if (cyclic[c] && (marks[c] & all) == all) {
      entry = q;
      break;
    }
  }
  if (entry < 0) return std::nullopt;
  AcceptingRun run;
  const Letter none = 0;
  auto letter_of = [&](const Edge& e) {
    // Any letter of the label: the first cube with its free propositions false.
    return e.label.empty() ? none : e.label.front().value;
  };
  for (std::int64_t q = entry; parent[q] >= 0; q = parent[q]) {
    run.prefix_states.push_back(static_cast<std::uint32_t>(parent[q]));
    run.prefix_letters.push_back(letter_of(*via[q]));
  }
  std::reverse(run.prefix_states.begin(), run.prefix_states.end());
  std::reverse(run.prefix_letters.begin(), run.prefix_letters.end());

  // The cycle: from the entry, repeatedly take a shortest path (inside the SCC) to
  // an edge with a still-missing mark, then a shortest path back to the entry.
  const std::uint32_t comp = s.component[entry];
  auto bfs_path = [&](std::uint32_t from, auto&& is_goal_edge) {
    // Returns edges (src, edge) from `from` ending with a goal edge.
    std::vector<std::int64_t> par(n, -1);
    std::vector<const Edge*> by(n, nullptr);
    std::vector<char> seen(n, 0);
    std::deque<std::uint32_t> q{from};
    seen[from] = 1;
    while (!q.empty()) {
      const std::uint32_t v = q.front();
      q.pop_front();
      for (const Edge& e : a.out(v)) {
        if (!live(e) || s.component[e.dst] != comp) continue;
        if (is_goal_edge(v, e)) {
          std::vector<std::pair<std::uint32_t, const Edge*>> path{{v, &e}};
          for (std::uint32_t w = v; w != from; w = static_cast<std::uint32_t>(par[w])) {
            path.emplace_back(static_cast<std::uint32_t>(par[w]), by[w]);
          }
          std::reverse(path.begin(), path.end());
          return path;
        }
        if (!seen[e.dst]) {
          seen[e.dst] = 1;
          par[e.dst] = v;
          by[e.dst] = &e;
          q.push_back(e.dst);
        }
      }
    }
    return std::vector<std::pair<std::uint32_t, const Edge*>>{};
  };
  AccMarks missing = all;
  std::uint32_t at = static_cast<std::uint32_t>(entry);
  do {
    auto path = bfs_path(at, [&](std::uint32_t v, const Edge& e) {
      return (EdgeMarks(a, v, e) & missing) != 0 || (missing == 0 && e.dst == entry);
    });
    for (const auto& [v, e] : path) {
      run.cycle_states.push_back(v);
      run.cycle_letters.push_back(letter_of(*e));
      missing &= ~EdgeMarks(a, v, *e);
      at = e->dst;
    }
    if (path.empty()) break;  // cannot happen in an accepting SCC
  } while (missing != 0);
  if (at != static_cast<std::uint32_t>(entry)) {
    auto back = bfs_path(at, [&](std::uint32_t, const Edge& e) { return e.dst == entry; });
    for (const auto& [v, e] : back) {
      run.cycle_states.push_back(v);
      run.cycle_letters.push_back(letter_of(*e));
    }
  }
  return run;
}

}  // namespace rtlplan::automata
