#pragma once
/// @file
/// LTL formulas as hash-consed DAG nodes (paper §II-A, syntax (3), extended
/// with the derived operators users write: X F G, -> <-> xor, R W M).
///
/// Structurally equal formulas are the same node: `a == b` and `hash()` are
/// O(1). A `Formula` is a small reference-counted handle; nodes are freed when
/// the last handle goes. Building formulas is thread-safe (one global table,
/// guarded by a mutex); handles may be copied across threads.
///
/// Constructors apply only the trivial identities that keep printing faithful:
/// `!!a = a`, `!1 = 0`, `!0 = 1`, and for `&`/`|`: flattening, sorting,
/// removal of duplicates and of the neutral constant, absorption by the
/// absorbing constant. Every other rewrite belongs to `Simplify`.
///
/// Children of `&` and `|` are kept sorted in a deterministic order that does
/// not depend on the order in which formulas were built: constants, then
/// literals by name (`a` before `!a`), then the rest by size, operator and
/// structure.
///
/// Allocates: when building a formula not seen before.  Throws: only
/// std::bad_alloc, and std::invalid_argument from the checked factories.

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace rtlplan::logic {

/// Operators. `kAnd`/`kOr` are n-ary (>= 2 children); the others have a fixed arity.
enum class Op : std::uint8_t {
  kFalse,    ///< constant false, printed `0`
  kTrue,     ///< constant true, printed `1`
  kAp,       ///< atomic proposition
  kNot,      ///< `!a`
  kX,        ///< next: `X a`
  kF,        ///< eventually: `F a`
  kG,        ///< always: `G a`
  kAnd,      ///< `a & b & ...`
  kOr,       ///< `a | b | ...`
  kImplies,  ///< `a -> b`
  kEquiv,    ///< `a <-> b`
  kXor,      ///< `a xor b`
  kU,        ///< strong until: `a U b`
  kR,        ///< weak release: `a R b` = `!(!a U !b)`
  kW,        ///< weak until: `a W b` = `(a U b) | G a`
  kM,        ///< strong release: `a M b` = `b U (a & b)`
};

/// Name of an operator for messages: "U", "&", "X", "atomic proposition", ...
std::string_view OpName(Op op) noexcept;

/// Number of children an operator takes; -1 for the n-ary `&` and `|`.
int Arity(Op op) noexcept;

namespace detail {
struct Node;
}

/// Handle to a hash-consed LTL formula node. Default-constructed: `false`.
class Formula {
 public:
  Formula() noexcept;
  Formula(const Formula& other) noexcept;
  Formula(Formula&& other) noexcept;
  Formula& operator=(const Formula& other) noexcept;
  Formula& operator=(Formula&& other) noexcept;
  ~Formula();

  // --- Factories ---------------------------------------------------------
  static Formula True();
  static Formula False();
  static Formula Constant(bool value);
  /// An atomic proposition; any non-empty name is allowed (the printer quotes
  /// names that are not plain identifiers). @throws std::invalid_argument if empty.
  static Formula Ap(std::string_view name);
  static Formula Not(Formula a);
  static Formula X(Formula a);
  static Formula F(Formula a);
  static Formula G(Formula a);
  static Formula And(std::vector<Formula> children);
  static Formula Or(std::vector<Formula> children);
  static Formula And(Formula a, Formula b);
  static Formula Or(Formula a, Formula b);
  static Formula Implies(Formula a, Formula b);
  static Formula Equiv(Formula a, Formula b);
  static Formula Xor(Formula a, Formula b);
  static Formula U(Formula a, Formula b);
  static Formula R(Formula a, Formula b);
  static Formula W(Formula a, Formula b);
  static Formula M(Formula a, Formula b);
  /// Any operator with its children. @throws std::invalid_argument on a wrong arity.
  static Formula Make(Op op, std::vector<Formula> children);

  // --- Cheap accessors ---------------------------------------------------
  Op op() const noexcept;
  std::size_t num_children() const noexcept;
  const Formula& child(std::size_t i) const noexcept;
  /// The children in order (sorted for `&` and `|`).
  const std::vector<Formula>& children() const noexcept;
  /// Name of an atomic proposition ("" for other operators).
  const std::string& ap_name() const noexcept;
  /// Unique among live nodes; stable while the node lives.
  std::uint32_t id() const noexcept;
  /// Structural hash; independent of construction order and process history.
  std::uint64_t hash() const noexcept;
  /// Nodes of the formula as a tree (shared subformulas counted each time), saturating.
  std::uint64_t tree_size() const noexcept;
  /// Longest root-to-leaf path (an atom has depth 1).
  std::uint32_t depth() const noexcept;

  bool is_true() const noexcept { return op() == Op::kTrue; }
  bool is_false() const noexcept { return op() == Op::kFalse; }
  bool is_constant() const noexcept { return is_true() || is_false(); }
  bool is_ap() const noexcept { return op() == Op::kAp; }
  /// An atomic proposition or its negation.
  bool is_literal() const noexcept;
  /// No temporal operator anywhere.
  bool is_boolean() const noexcept;
  /// Syntactically "purely eventual": equivalent to `F` of itself.
  bool is_eventual() const noexcept;
  /// Syntactically "purely universal": equivalent to `G` of itself.
  bool is_universal() const noexcept;
  /// No `X` anywhere (spin's translator needs that).
  bool is_x_free() const noexcept;

  friend bool operator==(const Formula& a, const Formula& b) noexcept { return a.node_ == b.node_; }
  /// Total order used for sorting `&`/`|` children (see the file comment).
  friend bool operator<(const Formula& a, const Formula& b) noexcept;

 private:
  explicit Formula(detail::Node* adopted) noexcept : node_(adopted) {}
  friend struct detail::Node;
  friend class FormulaFactory;
  detail::Node* node_;
};

/// Hash functor for unordered containers keyed by formulas.
struct FormulaHash {
  std::size_t operator()(const Formula& f) const noexcept {
    return static_cast<std::size_t>(f.hash());
  }
};

/// Three-way structural comparison behind `operator<`.
int Compare(const Formula& a, const Formula& b) noexcept;

/// The atomic propositions of `f`, sorted by name, each once.
std::vector<std::string> AtomicPropositions(const Formula& f);
/// The same for several formulas at once.
std::vector<std::string> AtomicPropositions(std::span<const Formula> formulas);

/// Number of live formula nodes in the process (for tests of reclamation).
std::size_t LiveNodeCount() noexcept;

}  // namespace rtlplan::logic
