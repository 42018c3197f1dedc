// HOA v1 and DOT writers.
#include <sstream>

#include "rtlplan/automata/io.h"

namespace rtlplan::automata {
namespace {

std::string Quote(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

// A label over AP indices: "0&!1 | 2", "t".
std::string HoaLabel(const std::vector<Cube>& cubes, std::size_t num_aps) {
  if (cubes.empty()) return "f";
  std::string out;
  for (std::size_t k = 0; k < cubes.size(); ++k) {
    const Cube& c = cubes[k];
    if (c.care == 0) return "t";
    if (k > 0) out += " | ";
    bool first = true;
    for (std::size_t v = 0; v < num_aps; ++v) {
      if (((c.care >> v) & 1) == 0) continue;
      if (!first) out += '&';
      first = false;
      if (((c.value >> v) & 1) == 0) out += '!';
      out += std::to_string(v);
    }
  }
  return out;
}

std::string Marks(AccMarks acc, int num_sets) {
  std::string out;
  for (int i = 0; i < num_sets; ++i) {
    if (((acc >> i) & 1) == 0) continue;
    out += out.empty() ? "{" : " ";
    out += std::to_string(i);
  }
  return out.empty() ? out : out + "}";
}

}  // namespace

std::string ToHoa(const Automaton& a, const HoaWriteOptions& options) {
  std::ostringstream out;
  out << "HOA: v1\n";
  if (!options.name.empty()) out << "name: " << Quote(options.name) << "\n";
  out << "States: " << a.num_states() << "\n";
  if (a.num_states() > 0) out << "Start: " << a.initial() << "\n";
  out << "AP: " << a.aps().size();
  for (const std::string& ap : a.aps()) out << " " << Quote(ap);
  out << "\n";
  const int sets = a.state_based() ? 1 : a.num_acc_sets();
  if (a.state_based()) {
    out << "acc-name: Buchi\nAcceptance: 1 Inf(0)\n";
  } else if (sets == 0) {
    out << "acc-name: all\nAcceptance: 0 t\n";
  } else {
    out << (sets == 1 ? std::string("acc-name: Buchi\n")
                      : "acc-name: generalized-Buchi " + std::to_string(sets) + "\n");
    out << "Acceptance: " << sets;
    for (int i = 0; i < sets; ++i) out << (i == 0 ? " " : "&") << "Inf(" << i << ")";
    out << "\n";
  }
  out << "properties: trans-labels explicit-labels "
      << (a.state_based() ? "state-acc" : "trans-acc");
  if (a.IsDeterministic()) out << " deterministic";
  out << "\n--BODY--\n";
  for (std::uint32_t q = 0; q < a.num_states(); ++q) {
    out << "State: " << q;
    if (!a.state_name(q).empty()) out << " " << Quote(a.state_name(q));
    if (a.state_based() && a.is_accepting(q)) out << " {0}";
    out << "\n";
    for (const Edge& e : a.out(q)) {
      if (e.label.empty()) continue;
      out << "[" << HoaLabel(e.label, a.aps().size()) << "] " << e.dst;
      if (!a.state_based()) {
        const std::string m = Marks(e.acc, sets);
        if (!m.empty()) out << " " << m;
      }
      out << "\n";
    }
  }
  out << "--END--\n";
  return out.str();
}

std::string ToDot(const Automaton& a, std::string_view title) {
  auto escape = [](const std::string& s) {
    std::string out;
    for (const char c : s) {
      if (c == '"' || c == '\\') out += '\\';
      out += c;
    }
    return out;
  };
  std::ostringstream out;
  out << "digraph automaton {\n  rankdir=LR;\n";
  if (!title.empty()) out << "  label=\"" << escape(std::string(title)) << "\";\n  labelloc=t;\n";
  out << "  node [shape=circle, fontname=\"Helvetica\"];\n  edge [fontname=\"Helvetica\"];\n";
  out << "  init [shape=point, label=\"\"];\n";
  for (std::uint32_t q = 0; q < a.num_states(); ++q) {
    out << "  " << q << " [label=\""
        << (a.state_name(q).empty() ? std::to_string(q) : escape(a.state_name(q))) << "\"";
    if (a.state_based() && a.is_accepting(q)) out << ", shape=doublecircle";
    out << "];\n";
  }
  if (a.num_states() > 0) out << "  init -> " << a.initial() << ";\n";
  for (std::uint32_t q = 0; q < a.num_states(); ++q) {
    for (const Edge& e : a.out(q)) {
      if (e.label.empty()) continue;
      std::string label = LabelToString(e.label, a.aps());
      if (!a.state_based()) label += " " + Marks(e.acc, a.num_acc_sets());
      out << "  " << q << " -> " << e.dst << " [label=\"" << escape(label) << "\"];\n";
    }
  }
  out << "}\n";
  return out.str();
}

}  // namespace rtlplan::automata
