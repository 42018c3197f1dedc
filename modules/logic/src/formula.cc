#include "rtlplan/logic/formula.h"

#include <algorithm>
#include <atomic>
#include <limits>
#include <mutex>
#include <set>
#include <stdexcept>
#include <unordered_map>

namespace rtlplan::logic {

namespace detail {

// Flags computed once when a node is made.
enum : std::uint8_t {
  kBoolean = 1 << 0,
  kEventual = 1 << 1,
  kUniversal = 1 << 2,
  kXFree = 1 << 3,
  kLiteral = 1 << 4,
};

struct Node {
  Op op = Op::kFalse;
  std::uint8_t flags = 0;
  bool immortal = false;
  std::uint32_t id = 0;
  std::uint32_t depth = 1;
  std::atomic<std::uint32_t> refs{1};
  std::uint64_t hash = 0;
  std::uint64_t tree_size = 1;
  std::vector<Formula> kids;  // each holds one reference
  Node* next_dead = nullptr;  // chains nodes waiting to be freed (no allocation)
  std::string name;           // atomic propositions only

  static Formula Adopt(Node* n) noexcept { return Formula(n); }
  static Node* Get(const Formula& f) noexcept { return f.node_; }
  // Takes the node out of a handle without touching its count.
  static Node* Steal(Formula& f) noexcept {
    Node* n = f.node_;
    f.node_ = nullptr;  // the handle's destructor then does nothing
    return n;
  }
};

}  // namespace detail

namespace {

using detail::Node;

std::uint64_t Mix(std::uint64_t h, std::uint64_t v) noexcept {
  // splitmix64-style combination: deterministic across runs and platforms.
  h ^= v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
  h ^= h >> 31;
  h *= 0xbf58476d1ce4e5b9ULL;
  h ^= h >> 29;
  return h;
}

std::uint64_t HashString(std::string_view s) noexcept {
  std::uint64_t h = 1469598103934665603ULL;  // FNV-1a
  for (const char c : s) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ULL;
  }
  return h;
}

// Open-addressing set of live nodes keyed by their structural hash (linear
// probing, tombstones on erase); no allocation per entry.
class NodeSet {
 public:
  NodeSet() : slots_(1024, nullptr) {}

  // Calls `match(node)` on each node with hash `h` until it returns true.
  template <class Match>
  Node* Find(std::uint64_t h, Match&& match) const {
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t i = h & mask;; i = (i + 1) & mask) {
      Node* n = slots_[i];
      if (n == nullptr) return nullptr;
      if (n != Tombstone() && n->hash == h && match(n)) return n;
    }
  }

  void Insert(Node* node) {
    if ((used_ + 1) * 4 > slots_.size() * 3) Rehash(live_ * 2 >= slots_.size() / 2 ? 2 : 1);
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t i = node->hash & mask;; i = (i + 1) & mask) {
      if (slots_[i] == nullptr) {
        ++used_;
        slots_[i] = node;
        break;
      }
      if (slots_[i] == Tombstone()) {
        slots_[i] = node;
        break;
      }
    }
    ++live_;
  }

  void Erase(Node* node) {
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t i = node->hash & mask;; i = (i + 1) & mask) {
      if (slots_[i] == node) {
        slots_[i] = Tombstone();
        --live_;
        return;
      }
      if (slots_[i] == nullptr) return;
    }
  }

  std::size_t live() const noexcept { return live_; }

 private:
  static Node* Tombstone() noexcept {
    static Node tomb;
    return &tomb;
  }
  // Rebuilds the table `factor` times larger, dropping tombstones.
  void Rehash(std::size_t factor) {
    std::vector<Node*> old(slots_.size() * factor, nullptr);
    old.swap(slots_);
    used_ = live_ = 0;
    for (Node* n : old) {
      if (n != nullptr && n != Tombstone()) Insert(n);
    }
  }

  std::vector<Node*> slots_;
  std::size_t used_ = 0;  // slots holding a node or a tombstone
  std::size_t live_ = 0;
};

// The process-wide table of live nodes.
struct Table {
  std::mutex mutex;
  NodeSet nodes;
  std::uint32_t next_id = 2;
};

Table& GetTable() {
  static Table* table = new Table();  // never destroyed: handles may outlive statics
  return *table;
}

Node* MakeConstant(Op op, std::uint32_t id) {
  Node* n = new Node();
  n->op = op;
  n->id = id;
  n->immortal = true;
  n->flags = detail::kBoolean | detail::kEventual | detail::kUniversal | detail::kXFree;
  n->hash = Mix(0x51ed270b27e5ULL, static_cast<std::uint64_t>(op));
  return n;
}

Node* FalseNode() {
  static Node* n = MakeConstant(Op::kFalse, 0);
  return n;
}
Node* TrueNode() {
  static Node* n = MakeConstant(Op::kTrue, 1);
  return n;
}

void AddRef(Node* n) noexcept {
  if (!n->immortal) n->refs.fetch_add(1, std::memory_order_relaxed);
}

// Drops one reference; frees the node (and, iteratively, its children) at zero.
// Drops one reference without freeing; false when it may be the last one.
bool ReleaseShared(Node* n) noexcept {
  if (n->immortal) return true;
  std::uint32_t r = n->refs.load(std::memory_order_relaxed);
  while (r > 1) {
    if (n->refs.compare_exchange_weak(r, r - 1, std::memory_order_acq_rel)) return true;
  }
  return false;
}

// Drops the possibly last reference under the lock, where lookups revive nodes;
// true when the node left the table and must be freed.
bool ReleaseLast(Node* n) noexcept {
  Table& t = GetTable();
  std::lock_guard<std::mutex> lock(t.mutex);
  if (n->refs.fetch_sub(1, std::memory_order_acq_rel) != 1) return false;
  t.nodes.Erase(n);
  return true;
}

// Drops one reference; frees the node (and, iteratively, its children) at zero.
void Release(Node* n) noexcept {
  if (ReleaseShared(n) || !ReleaseLast(n)) return;
  // Dead nodes wait in a list chained through the nodes themselves: no allocation and
  // no thread-local state, so releasing works during static destruction too.
  Node* pending = n;
  n->next_dead = nullptr;
  while (pending != nullptr) {
    Node* current = pending;
    pending = current->next_dead;
    for (Formula& k : current->kids) {
      Node* kid = Node::Steal(k);
      if (!ReleaseShared(kid) && ReleaseLast(kid)) {
        kid->next_dead = pending;
        pending = kid;
      }
    }
    current->kids.clear();
    delete current;
  }
}

// The i-th child's node.
Node* Kid(const Node* n, std::size_t i) noexcept { return Node::Get(n->kids[i]); }

int Rank(const Node* n) noexcept {
  if (n->op == Op::kFalse || n->op == Op::kTrue) return 0;
  if (n->op == Op::kAp || (n->op == Op::kNot && Kid(n, 0)->op == Op::kAp)) return 1;
  return 2;
}

int CompareNodes(const Node* a, const Node* b) noexcept {
  if (a == b) return 0;
  const int ra = Rank(a), rb = Rank(b);
  if (ra != rb) return ra < rb ? -1 : 1;
  if (ra == 0) return a->op == Op::kFalse ? -1 : 1;
  if (ra == 1) {
    const std::string& na = a->op == Op::kAp ? a->name : Kid(a, 0)->name;
    const std::string& nb = b->op == Op::kAp ? b->name : Kid(b, 0)->name;
    if (const int c = na.compare(nb); c != 0) return c < 0 ? -1 : 1;
    return a->op == Op::kAp ? -1 : 1;
  }
  if (a->tree_size != b->tree_size) return a->tree_size < b->tree_size ? -1 : 1;
  if (a->op != b->op) return a->op < b->op ? -1 : 1;
  if (a->kids.size() != b->kids.size()) return a->kids.size() < b->kids.size() ? -1 : 1;
  for (std::size_t i = 0; i < a->kids.size(); ++i) {
    if (const int c = CompareNodes(Kid(a, i), Kid(b, i)); c != 0) return c;
  }
  if (const int c = a->name.compare(b->name); c != 0) return c < 0 ? -1 : 1;
  return 0;  // unreachable for distinct hash-consed nodes
}

std::uint8_t ComputeFlags(Op op, const std::vector<Formula>& kids) noexcept {
  auto all = [&](std::uint8_t flag) {
    return std::all_of(kids.begin(), kids.end(),
                       [&](const Formula& k) { return (Node::Get(k)->flags & flag) != 0; });
  };
  auto has = [&](std::size_t i, std::uint8_t flag) {
    return (Node::Get(kids[i])->flags & flag) != 0;
  };
  std::uint8_t f = 0;
  const bool boolean_op = op == Op::kAp || op == Op::kNot || op == Op::kAnd || op == Op::kOr ||
                          op == Op::kImplies || op == Op::kEquiv || op == Op::kXor;
  if (boolean_op && all(detail::kBoolean)) f |= detail::kBoolean;
  if (op != Op::kX && all(detail::kXFree)) f |= detail::kXFree;
  if (op == Op::kAp || (op == Op::kNot && kids[0].op() == Op::kAp)) f |= detail::kLiteral;
  bool ev = false, un = false;
  switch (op) {
    case Op::kFalse:
    case Op::kTrue:
      ev = un = true;
      break;
    case Op::kAp:
      break;
    case Op::kNot:
      ev = has(0, detail::kUniversal);
      un = has(0, detail::kEventual);
      break;
    case Op::kX:
      ev = has(0, detail::kEventual);
      un = has(0, detail::kUniversal);
      break;
    case Op::kF:
      ev = true;
      un = has(0, detail::kUniversal);
      break;
    case Op::kG:
      ev = has(0, detail::kEventual);
      un = true;
      break;
    case Op::kAnd:
    case Op::kOr:
      ev = all(detail::kEventual);
      un = all(detail::kUniversal);
      break;
    case Op::kImplies:
      ev = has(0, detail::kUniversal) && has(1, detail::kEventual);
      un = has(0, detail::kEventual) && has(1, detail::kUniversal);
      break;
    case Op::kEquiv:
    case Op::kXor:
      break;
    case Op::kU:  // a U e == e when e is eventual
      ev = has(1, detail::kEventual);
      break;
    case Op::kR:  // a R u == u when u is universal
      un = has(1, detail::kUniversal);
      break;
    case Op::kW:  // a W b == b | G a when b is eventual
      ev = has(0, detail::kEventual) && has(1, detail::kEventual);
      un = has(0, detail::kUniversal) && has(1, detail::kUniversal);
      break;
    case Op::kM:  // a M b == a & b when both are eventual
      ev = has(0, detail::kEventual) && has(1, detail::kEventual);
      break;
  }
  if (ev) f |= detail::kEventual;
  if (un) f |= detail::kUniversal;
  return f;
}

// Finds or creates the node (op, kids, name).
Formula Intern(Op op, std::vector<Formula> kids, std::string_view name = {}) {
  std::uint64_t h = Mix(0x7a3c19e5d2b48f61ULL, static_cast<std::uint64_t>(op));
  if (op == Op::kAp) h = Mix(h, HashString(name));
  for (const Formula& k : kids) h = Mix(h, k.hash());

  Table& t = GetTable();
  {
    std::unique_lock<std::mutex> lock(t.mutex);
    Node* found = t.nodes.Find(h, [&](const Node* n) {
      return n->op == op && n->kids == kids && (op != Op::kAp || n->name == name);
    });
    if (found != nullptr) {
      found->refs.fetch_add(1, std::memory_order_relaxed);
      lock.unlock();
      return Node::Adopt(found);  // `kids` releases its references on return
    }
    Node* n = new Node();
    n->op = op;
    n->id = t.next_id++;
    n->hash = h;
    n->name = std::string(name);
    n->flags = ComputeFlags(op, kids);
    std::uint64_t size = 1;
    std::uint32_t depth = 0;
    for (const Formula& f : kids) {
      const Node* k = Node::Get(f);
      size = (size > std::numeric_limits<std::uint64_t>::max() - k->tree_size)
                 ? std::numeric_limits<std::uint64_t>::max()
                 : size + k->tree_size;
      depth = std::max(depth, k->depth);
    }
    n->tree_size = size;
    n->depth = depth + 1;
    n->kids = std::move(kids);
    t.nodes.Insert(n);
    return Node::Adopt(n);
  }
}

Formula Unary(Op op, Formula a) {
  std::vector<Formula> kids;
  kids.push_back(std::move(a));
  return Intern(op, std::move(kids));
}
Formula Binary(Op op, Formula a, Formula b) {
  std::vector<Formula> kids;
  kids.reserve(2);
  kids.push_back(std::move(a));
  kids.push_back(std::move(b));
  return Intern(op, std::move(kids));
}

// Shared work of And and Or: flatten, drop `neutral`, stop at `absorbing`, sort, dedupe.
Formula Nary(Op op, std::vector<Formula> children) {
  const Op neutral = op == Op::kAnd ? Op::kTrue : Op::kFalse;
  const Op absorbing = op == Op::kAnd ? Op::kFalse : Op::kTrue;
  std::vector<Formula> flat;
  flat.reserve(children.size());
  for (Formula& c : children) {
    if (c.op() == op) {
      for (std::size_t i = 0; i < c.num_children(); ++i) flat.push_back(c.child(i));
    } else if (c.op() == absorbing) {
      return Formula::Constant(absorbing == Op::kTrue);
    } else if (c.op() != neutral) {
      flat.push_back(std::move(c));
    }
  }
  std::sort(flat.begin(), flat.end());
  flat.erase(std::unique(flat.begin(), flat.end()), flat.end());
  if (flat.empty()) return Formula::Constant(neutral == Op::kTrue);
  if (flat.size() == 1) return flat[0];
  return Intern(op, std::move(flat));
}

}  // namespace

std::string_view OpName(Op op) noexcept {
  switch (op) {
    case Op::kFalse:
      return "false";
    case Op::kTrue:
      return "true";
    case Op::kAp:
      return "atomic proposition";
    case Op::kNot:
      return "!";
    case Op::kX:
      return "X";
    case Op::kF:
      return "F";
    case Op::kG:
      return "G";
    case Op::kAnd:
      return "&";
    case Op::kOr:
      return "|";
    case Op::kImplies:
      return "->";
    case Op::kEquiv:
      return "<->";
    case Op::kXor:
      return "xor";
    case Op::kU:
      return "U";
    case Op::kR:
      return "R";
    case Op::kW:
      return "W";
    case Op::kM:
      return "M";
  }
  return "?";
}

int Arity(Op op) noexcept {
  switch (op) {
    case Op::kFalse:
    case Op::kTrue:
    case Op::kAp:
      return 0;
    case Op::kNot:
    case Op::kX:
    case Op::kF:
    case Op::kG:
      return 1;
    case Op::kAnd:
    case Op::kOr:
      return -1;
    default:
      return 2;
  }
}

// --- Handle plumbing --------------------------------------------------------

Formula::Formula() noexcept : node_(FalseNode()) {}
Formula::Formula(const Formula& other) noexcept : node_(other.node_) {
  if (node_) AddRef(node_);
}
// A moved-from handle is `false`.
Formula::Formula(Formula&& other) noexcept : node_(other.node_) { other.node_ = FalseNode(); }
Formula& Formula::operator=(const Formula& other) noexcept {
  if (this != &other) {
    if (other.node_) AddRef(other.node_);
    if (node_) Release(node_);
    node_ = other.node_;
  }
  return *this;
}
Formula& Formula::operator=(Formula&& other) noexcept {
  if (this != &other) {
    if (node_) Release(node_);
    node_ = other.node_;
    other.node_ = FalseNode();
  }
  return *this;
}
Formula::~Formula() {
  if (node_) Release(node_);
}

// --- Factories --------------------------------------------------------------

Formula Formula::True() { return Formula(TrueNode()); }
Formula Formula::False() { return Formula(FalseNode()); }
Formula Formula::Constant(bool value) { return value ? True() : False(); }

Formula Formula::Ap(std::string_view name) {
  if (name.empty()) throw std::invalid_argument("Formula::Ap: the name must not be empty");
  return Intern(Op::kAp, {}, name);
}

Formula Formula::Not(Formula a) {
  switch (a.op()) {
    case Op::kTrue:
      return False();
    case Op::kFalse:
      return True();
    case Op::kNot:
      return a.child(0);
    default:
      return Unary(Op::kNot, std::move(a));
  }
}

Formula Formula::X(Formula a) { return Unary(Op::kX, std::move(a)); }
Formula Formula::F(Formula a) { return Unary(Op::kF, std::move(a)); }
Formula Formula::G(Formula a) { return Unary(Op::kG, std::move(a)); }
Formula Formula::And(std::vector<Formula> children) { return Nary(Op::kAnd, std::move(children)); }
Formula Formula::Or(std::vector<Formula> children) { return Nary(Op::kOr, std::move(children)); }
Formula Formula::And(Formula a, Formula b) {
  return And(std::vector<Formula>{std::move(a), std::move(b)});
}
Formula Formula::Or(Formula a, Formula b) {
  return Or(std::vector<Formula>{std::move(a), std::move(b)});
}
Formula Formula::Implies(Formula a, Formula b) {
  return Binary(Op::kImplies, std::move(a), std::move(b));
}
Formula Formula::Equiv(Formula a, Formula b) {
  return Binary(Op::kEquiv, std::move(a), std::move(b));
}
Formula Formula::Xor(Formula a, Formula b) { return Binary(Op::kXor, std::move(a), std::move(b)); }
Formula Formula::U(Formula a, Formula b) { return Binary(Op::kU, std::move(a), std::move(b)); }
Formula Formula::R(Formula a, Formula b) { return Binary(Op::kR, std::move(a), std::move(b)); }
Formula Formula::W(Formula a, Formula b) { return Binary(Op::kW, std::move(a), std::move(b)); }
Formula Formula::M(Formula a, Formula b) { return Binary(Op::kM, std::move(a), std::move(b)); }

Formula Formula::Make(Op op, std::vector<Formula> children) {
  const int arity = Arity(op);
  if (op == Op::kAp) throw std::invalid_argument("Formula::Make: use Formula::Ap for propositions");
  if (arity >= 0 && children.size() != static_cast<std::size_t>(arity)) {
    throw std::invalid_argument("Formula::Make: operator '" + std::string(OpName(op)) + "' takes " +
                                std::to_string(arity) + " operands, got " +
                                std::to_string(children.size()));
  }
  switch (op) {
    case Op::kFalse:
      return False();
    case Op::kTrue:
      return True();
    case Op::kNot:
      return Not(std::move(children[0]));
    case Op::kAnd:
      return And(std::move(children));
    case Op::kOr:
      return Or(std::move(children));
    case Op::kX:
    case Op::kF:
    case Op::kG:
      return Unary(op, std::move(children[0]));
    default:
      return Binary(op, std::move(children[0]), std::move(children[1]));
  }
}

// --- Accessors --------------------------------------------------------------

Op Formula::op() const noexcept { return node_->op; }
std::size_t Formula::num_children() const noexcept { return node_->kids.size(); }
const Formula& Formula::child(std::size_t i) const noexcept { return node_->kids[i]; }
const std::vector<Formula>& Formula::children() const noexcept { return node_->kids; }
const std::string& Formula::ap_name() const noexcept { return node_->name; }
std::uint32_t Formula::id() const noexcept { return node_->id; }
std::uint64_t Formula::hash() const noexcept { return node_->hash; }
std::uint64_t Formula::tree_size() const noexcept { return node_->tree_size; }
std::uint32_t Formula::depth() const noexcept { return node_->depth; }
bool Formula::is_literal() const noexcept { return (node_->flags & detail::kLiteral) != 0; }
bool Formula::is_boolean() const noexcept { return (node_->flags & detail::kBoolean) != 0; }
bool Formula::is_eventual() const noexcept { return (node_->flags & detail::kEventual) != 0; }
bool Formula::is_universal() const noexcept { return (node_->flags & detail::kUniversal) != 0; }
bool Formula::is_x_free() const noexcept { return (node_->flags & detail::kXFree) != 0; }

int Compare(const Formula& a, const Formula& b) noexcept {
  return CompareNodes(Node::Get(a), Node::Get(b));
}
bool operator<(const Formula& a, const Formula& b) noexcept { return Compare(a, b) < 0; }

std::vector<std::string> AtomicPropositions(std::span<const Formula> formulas) {
  std::set<std::string> names;
  std::vector<const Node*> stack;
  std::unordered_map<const Node*, bool> seen;
  for (const Formula& f : formulas) stack.push_back(Node::Get(f));
  while (!stack.empty()) {
    const Node* n = stack.back();
    stack.pop_back();
    if (!seen.emplace(n, true).second) continue;
    if (n->op == Op::kAp) names.insert(n->name);
    for (const Formula& k : n->kids) stack.push_back(Node::Get(k));
  }
  return {names.begin(), names.end()};
}

std::vector<std::string> AtomicPropositions(const Formula& f) {
  return AtomicPropositions(std::span<const Formula>(&f, 1));
}

std::size_t LiveNodeCount() noexcept {
  Table& t = GetTable();
  std::lock_guard<std::mutex> lock(t.mutex);
  return t.nodes.live();
}

}  // namespace rtlplan::logic
