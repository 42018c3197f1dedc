#include "rtlplan/automata/automaton.h"

#include <algorithm>
#include <stdexcept>

#include "rtlplan/logic/printer.h"
#include "scc.h"

namespace rtlplan::automata {

Automaton::Automaton(std::vector<std::string> aps, bool state_based, int num_acc_sets)
    : aps_(std::move(aps)), state_based_(state_based), num_acc_sets_(num_acc_sets) {
  if (aps_.size() > 64) {
    throw std::invalid_argument("Automaton: at most 64 propositions (got " +
                                std::to_string(aps_.size()) + ")");
  }
  if (num_acc_sets < 0 || num_acc_sets > 32) {
    throw std::invalid_argument("Automaton: 0 to 32 acceptance sets (got " +
                                std::to_string(num_acc_sets) + ")");
  }
  if (state_based_) num_acc_sets_ = 1;
}

std::uint32_t Automaton::AddState(std::string name) {
  out_.emplace_back();
  accepting_.push_back(false);
  names_.push_back(std::move(name));
  return static_cast<std::uint32_t>(out_.size() - 1);
}

void Automaton::AddEdge(std::uint32_t src, std::uint32_t dst, std::vector<Cube> label,
                        AccMarks acc) {
  if (src >= out_.size() || dst >= out_.size()) {
    throw std::invalid_argument("Automaton::AddEdge: state out of range (" + std::to_string(src) +
                                " -> " + std::to_string(dst) + ", " + std::to_string(out_.size()) +
                                " states)");
  }
  out_[src].push_back(Edge{dst, std::move(label), acc});
}

void Automaton::SetAccepting(std::uint32_t s, bool accepting) {
  if (s >= out_.size()) throw std::invalid_argument("Automaton::SetAccepting: state out of range");
  accepting_[s] = accepting;
}

void Automaton::SetInitial(std::uint32_t s) {
  if (s >= out_.size()) throw std::invalid_argument("Automaton::SetInitial: state out of range");
  initial_ = s;
}

std::size_t Automaton::num_edges() const noexcept {
  std::size_t n = 0;
  for (const auto& o : out_) n += o.size();
  return n;
}

int Automaton::ap_index(const std::string& name) const noexcept {
  for (std::size_t i = 0; i < aps_.size(); ++i) {
    if (aps_[i] == name) return static_cast<int>(i);
  }
  return -1;
}

bool Automaton::IsDeterministic() const {
  BddManager m;
  for (const auto& edges : out_) {
    if (edges.size() < 2) continue;  // one edge (or none) overlaps nothing
    Bdd seen = kBddFalse;
    for (const Edge& e : edges) {
      const Bdd l = m.FromCubes(e.label);
      if (m.And(seen, l) != kBddFalse) return false;
      seen = m.Or(seen, l);
    }
  }
  return true;
}

bool Accepts(const Automaton& a, const logic::LassoWord& word) {
  if (word.cycle.empty())
    throw std::invalid_argument("Accepts: the word's cycle must not be empty");
  if (a.num_states() == 0) return false;
  // Letters of the word re-indexed to the automaton's propositions.
  std::vector<int> map(word.aps.size(), -1);
  for (std::size_t i = 0; i < word.aps.size(); ++i) map[i] = a.ap_index(word.aps[i]);
  const std::size_t n = word.prefix.size() + word.cycle.size();
  std::vector<Letter> letters(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Letter l = i < word.prefix.size() ? word.prefix[i] : word.cycle[i - word.prefix.size()];
    Letter m = 0;
    for (std::size_t b = 0; b < map.size(); ++b) {
      if (map[b] >= 0 && ((l >> b) & 1)) m |= Letter{1} << map[b];
    }
    letters[i] = m;
  }
  auto next = [&](std::size_t i) { return i + 1 < n ? i + 1 : word.prefix.size(); };

  // The product of the automaton with the lasso, explored from (initial, 0).
  const std::uint32_t states = a.num_states();
  auto id = [&](std::uint32_t q, std::size_t i) { return static_cast<std::uint32_t>(q * n + i); };
  std::vector<std::vector<std::pair<std::uint32_t, AccMarks>>> succ(states * n);
  std::vector<char> seen(states * n, 0);
  std::vector<std::uint32_t> stack{id(a.initial(), 0)};
  seen[stack[0]] = 1;
  while (!stack.empty()) {
    const std::uint32_t v = stack.back();
    stack.pop_back();
    const std::uint32_t q = v / n;
    const std::size_t i = v % n;
    for (const Edge& e : a.out(q)) {
      if (!Matches(e.label, letters[i])) continue;
      const AccMarks acc = a.state_based() ? (a.is_accepting(q) ? 1u : 0u) : e.acc;
      const std::uint32_t w = id(e.dst, next(i));
      succ[v].push_back({w, acc});
      if (!seen[w]) {
        seen[w] = 1;
        stack.push_back(w);
      }
    }
  }
  const AccMarks all =
      a.num_acc_sets() >= 32 ? ~AccMarks{0} : ((AccMarks{1} << a.num_acc_sets()) - 1);
  const SccResult sccs =
      ComputeSccs(static_cast<std::uint32_t>(succ.size()), [&](std::uint32_t v, auto&& visit) {
        for (const auto& [w, acc] : succ[v]) visit(w);
      });
  std::vector<AccMarks> marks(sccs.count, 0);
  std::vector<char> cyclic(sccs.count, 0);
  for (std::uint32_t v = 0; v < succ.size(); ++v) {
    if (!seen[v]) continue;
    for (const auto& [w, acc] : succ[v]) {
      if (sccs.component[v] == sccs.component[w]) {
        cyclic[sccs.component[v]] = 1;
        marks[sccs.component[v]] |= acc;
      }
    }
  }
  for (std::uint32_t c = 0; c < sccs.count; ++c) {
    if (cyclic[c] && (marks[c] & all) == all) return true;
  }
  return false;
}

std::string LabelToString(std::span<const Cube> cubes, const std::vector<std::string>& aps) {
  if (cubes.empty()) return "0";
  std::string out;
  for (std::size_t k = 0; k < cubes.size(); ++k) {
    if (k > 0) out += " | ";
    const Cube& c = cubes[k];
    if (c.care == 0) return "1";
    bool first = true;
    for (std::size_t v = 0; v < aps.size(); ++v) {
      if (((c.care >> v) & 1) == 0) continue;
      if (!first) out += " & ";
      first = false;
      if (((c.value >> v) & 1) == 0) out += '!';
      out += logic::QuoteApName(aps[v]);
    }
  }
  return out;
}

}  // namespace rtlplan::automata
