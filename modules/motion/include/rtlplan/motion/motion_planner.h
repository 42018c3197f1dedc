#pragma once
/// @file
/// The motion planner (paper §IV-B): at 1 kHz, turns the behaviour the task
/// planner chose into a safe, stable reference velocity ẋ_ref.
///
/// - Nominal motions, QP (8): track the motion's reference with a CLF on
///   e = x − x*, V = ‖e‖², relaxed by η ≥ 0 weighted by λ, while every safety CBF
///   holds as a hard constraint (safety over stability):
///       min ‖v‖² + λη²  s.t.  2eᵀ(f̂(x) − ẋ* + v) ≤ −αV + η,
///                             ∇B_i·(f̂(x) + v) ≥ −γ B_i,   |f̂ + v|_∞ ≤ v_max.
///   ẋ_ref = f̂(x) + v. The target x* is the prior work's Algorithm 1: the closest
///   reference sample, searched in a window around the previous index (so a loop
///   that crosses itself does not make x* jump), plus a look-ahead of L samples,
///   wrapping around for periodic references and holding the end otherwise.
/// - STL reach tasks F[0,t*] ‖x − p‖ ≤ ε, QP (9): the time-varying CBF
///   B(x, t) = (ε' + γ(t))² − ‖x − p‖² (ε' = tightening·ε ≤ ε, so that a push does
///   not cost the deadline) with γ(t) = k (e^{−t/τ} − e^{−t*/τ}) / (1 − e^{−t*/τ})
///   for t < t* (0 after) — or the linear γ(t) = k (1 − t/t*) of [19] —,
///   k = ‖p − x(0)‖ − ε' + margin, and t* = ‖x(0) − p‖ / v_u
///   unless a deadline is given:  min ‖v‖²  s.t.  ∂B/∂x·v + ∂B/∂t ≥ −γ_B B + ‖∂B/∂x‖ δ,
///   safety, speed (δ: the disturbance speed the reach withstands, see ReachTask).
/// - Mixing (§IV-B.3): on a switch, ẋ_ref blends from the command at the switch to
///   the new behaviour's over Δt, once per switch; the blend is projected onto the
///   safety constraints, so the CBFs hold during it too — and, when the new
///   behaviour is a reach task, onto its STL constraint, so a blend longer than t*
///   cannot cost the deadline.
///
/// - Full pose (docs/full-pose.md): the orientation q is steered alongside, by
///   ω_ref, with the orientation error e_R = OrientationError(q*, q) = Log(q* ⊗ q⁻¹)
///   (the geodesic on SO(3), whichever sign q has) and V_R = ‖e_R‖², for which
///   dV_R/dt = 2 e_Rᵀ(ω* − ω) exactly (J_l⁻¹(e) e = e). A full-pose motion gives
///   (f̂, ω̂) = f̂(x, q) and q*, ω* at the position's target sample, and
///       min ‖u‖² + λη²  s.t.  −2e_Rᵀ(ω̂ + u − ω*) ≤ −α_R V_R + η,  |ω̂ + u|_∞ ≤ ω_max,
///   ω_ref = ω̂ + u. A reach task with an orientation reaches q_T within θ_ε by the
///   same t*, through the CBF B_R = (θ' + γ_R(t))² − ‖e_R‖², γ_R = k_R (1 − t/t_R) until
///   t_R = 0.8 t* (0 after), k_R = ‖e_R(0)‖ − θ' + margin (linear: the tube shrinks at about
///   1.25 ω_u, which the angular speed limit can follow, and closes a fifth of t* early):
///   2e_Rᵀω + 2(θ' + γ_R)γ̇_R ≥ −γ_B B_R. Every other
///   behaviour (position-only motions, hold, reaches without an orientation) holds the
///   orientation the tool has once its switch's blend is over (ω* = 0, ω̂ = k_R e_R): a
///   position-only task keeps the tool as it was, as before full pose. The blend of a switch blends
///   ω_ref too. No safety barrier depends on the orientation.
///
/// Safety CBFs: half-spaces n·x ≥ d (B = n·x − d), keep-out spheres
/// (B = ‖x − c‖² − r²) and capsules (B = dist(x, segment)² − r²), at most
/// kMaxBarriers of them in all, which may move (Update*: a person's hand); and the
/// workspace box, whose faces bound the velocity. Units: m, m/s, s.
///
/// A reach task within ε of its target is satisfied (`reached`), and the planner settles
/// there. Where the shrinking tube outruns the speed limit, the STL row cannot hold: the
/// command then heads for the target at the speed limit, safety kept, status kRelaxed.
///
/// Allocates: in the constructor and in the Set* calls.  `Step` allocates nothing and
/// never throws; an infeasible safety QP yields ẋ_ref = 0 (hold still) and a counter.

#include <array>
#include <cstdint>
#include <vector>

#include "rtlplan/core/fixed_vector.h"
#include "rtlplan/core/math.h"
#include "rtlplan/ds/nominal_motion.h"
#include "rtlplan/qp/dense_qp.h"

namespace rtlplan::motion {

inline constexpr int kMaxBarriers = 8;

struct HalfSpace {
  Vec3 normal = Vec3::UnitZ();  ///< unit normal pointing into the safe side
  double offset = 0.0;          ///< safe set: normal·x >= offset, m
};

struct Sphere {
  Vec3 center = Vec3::Zero();  ///< m
  double radius = 0.0;         ///< keep-out radius, m
};

/// A keep-out capsule: the points within `radius` of the segment a–b (a limb).
struct Capsule {
  Vec3 a = Vec3::Zero(), b = Vec3::Zero();  ///< the segment's ends, m
  double radius = 0.0;                      ///< keep-out radius, m
};

/// An axis-aligned box the tool stays inside (the workspace).
struct Box {
  Vec3 min = Vec3::Constant(-1e9), max = Vec3::Constant(1e9);  ///< m
};

struct MotionConfig {
  double alpha = 20.0;            ///< CLF rate α, 1/s
  double lambda = 1000.0;         ///< weight λ of the relaxation η
  double barrier_gain = 5.0;      ///< γ of the safety and STL CBFs, 1/s
  double max_speed = 0.5;         ///< |ẋ_ref|_∞, m/s
  double mixing_duration = 0.67;  ///< Δt of the blend on a switch, s
  /// δ_s, m/s: the safety rows are made robust to the tool lagging its command by up
  /// to this speed (the output stage's smoothing, the controller's tracking):
  /// ∂B/∂x·v + ∂B/∂t ≥ −γ B + ‖∂B/∂x‖ δ_s. Against an obstacle the nominal flow pushes
  /// into, the tool then rests δ_s/γ (0.4 mm) outside the barrier rather than on it,
  /// where a lag of micrometres would take it inside.
  double barrier_robustness = 0.002;
  double orientation_alpha = 10.0;  ///< α_R of the orientation CLF, 1/s
  double max_angular_speed = 1.0;   ///< |ω_ref|_∞, rad/s
  /// k_R, 1/s: the pull towards a held orientation (ω̂ = k_R e_R), as a full-pose
  /// motion's own field pulls towards its curve; 2 k_R >= α_R makes the CLF hold unrelaxed.
  double orientation_gain = 5.0;
  std::vector<HalfSpace> half_spaces;
  std::vector<Sphere> spheres;
  std::vector<Capsule> capsules;
  /// The workspace: its six faces are barriers too, kept as bounds on the velocity
  /// (axis-aligned, so they cost no QP row): ẋ_i ≥ −γ (x_i − min_i), ẋ_i ≤ γ (max_i − x_i).
  Box workspace;
};

/// An STL reach task F[0,t*] ‖x − target‖ ≤ ε.
struct ReachTask {
  Vec3 target = Vec3::Zero();
  double epsilon = 0.05;       ///< m
  double speed = 0.2;          ///< v_u, m/s (t* = ‖x(0) − target‖ / v_u, at least the blend)
  double deadline = 0.0;       ///< t*, s; 0: from speed
  double margin = 0.05;        ///< added to γ(0), m
  double time_constant = 1.0;  ///< τ of the exponential γ, s
  bool linear = false;         ///< γ(t) = k (1 − t/t*) (Lindemann & Dimarogonas [19]) instead
  /// The barrier's tube ends at tightening·ε, not at ε: room for disturbances.
  double tightening = 0.5;
  /// δ: the speed at which a disturbance (a push) may move the tool, m/s. The STL row
  /// is made robust to it: ∂B/∂x·v + ∂B/∂t ≥ −γ_B B + ‖∂B/∂x‖ δ, so that B keeps
  /// rising while something pushes the tool at up to δ (a 20 N push against the
  /// impedance's 150 N·s/m moves it at 0.13 m/s).
  double disturbance = 0.15;
  /// Also reach `orientation` within `angle_tolerance` by the same t* (full pose).
  bool orient = false;
  Quat orientation = Quat::Identity();  ///< unit, w first
  double angle_tolerance = 0.1;         ///< θ_ε, rad
  double angle_margin = 0.1;            ///< added to γ_R(0), rad
  /// ω_u, rad/s: without a deadline, t* = max(‖x(0) − target‖ / v_u, θ(0) / ω_u, the switch's
  /// blend `mixing_duration`), θ(0) the
  /// angle to turn, so that a reach close by but turned far gets the time to turn.
  double angular_speed = 0.5;
};

enum class StepStatus : std::uint8_t { kOk, kRelaxed, kFallback };

struct MotionOutput {
  Vec3 x_ref_dot = Vec3::Zero();      ///< commanded velocity, m/s
  double eta = 0.0;                   ///< CLF relaxation used, >= 0
  double lyapunov = 0.0;              ///< V(e) (nominal motions; 0 in a reach or hold)
  double barrier = 0.0;               ///< smallest safety B_i(x) (+inf with none)
  double stl_barrier = 0.0;           ///< B(x, t) of the reach task (0 when none runs)
  double deadline = 0.0;              ///< t* of the reach task, s
  Vec3 target = Vec3::Zero();         ///< x* this tick
  int target_index = 0;               ///< sample of the reference
  int active = 0;                     ///< constraints at their bound
  std::uint32_t active_barriers = 0;  ///< bit i: safety barrier i at its bound
  bool blending = false;              ///< inside a switch's Δt
  bool reached = false;  ///< reach task: within ε of the target (and θ_ε of its orientation)
  Vec3 omega_ref = Vec3::Zero();               ///< commanded angular velocity, rad/s (base)
  Quat target_orientation = Quat::Identity();  ///< q* this tick
  double orientation_error = 0.0;              ///< ‖e_R‖, rad
  double orientation_barrier = 0.0;  ///< B_R of a reach with an orientation (0 otherwise), rad²
  qp::SolveStatus qp_status = qp::SolveStatus::kSolved;
};

struct MotionCounters {
  std::uint64_t steps = 0, relaxed = 0, infeasible = 0, iteration_limit = 0;
};

class MotionPlanner {
 public:
  /// @throws std::invalid_argument on non-positive gains or more than kMaxBarriers barriers.
  explicit MotionPlanner(MotionConfig config);

  /// Follow a nominal motion from time t (the motion must outlive its use).
  void SetNominal(const ds::NominalMotion* motion, double t);
  /// Run a reach task from time t, starting at x (with orientation q).
  void SetReach(const ReachTask& task, const Vec3& x, double t);
  void SetReach(const ReachTask& task, const Vec3& x, const Quat& q, double t);
  /// Hold still (zero nominal velocity, safety kept).
  void SetHold(double t);
  /// Hold at `at` (the spec's built-in `hold` behaviour): a pull back to it (gain γ, the
  /// barrier gain), safety kept; V = |x − at|² is reported as a nominal motion's is.
  void SetHold(double t, const Vec3& at);
  /// The running reach's target moved (a person's hand): where it is and how fast it
  /// goes. The tube's centre follows it, and the STL row gains the target's velocity
  /// (∂B/∂t = 2 r γ̇ + 2 (x − c)·ċ), so that B keeps rising while the target moves.
  /// Its deadline and tube stay those set at the start. Real-time safe.
  void UpdateReachTarget(const Vec3& target, const Vec3& velocity) noexcept;

  /// One 1 kHz step at pose (x, q) and time t. Real-time safe.
  StepStatus Step(const Vec3& x, const Quat& q, double t, MotionOutput& out) noexcept;
  /// Position only: the tool taken to be at the orientation it holds (ω_ref = 0 unless a
  /// full-pose behaviour runs).
  StepStatus Step(const Vec3& x, double t, MotionOutput& out) noexcept;

  /// t* of the running reach, s (as set by SetReach: given, or from the speeds).
  double reach_deadline() const noexcept { return reach_deadline_; }
  /// The reach task's γ(t) and its derivative (t from the task's start).
  double Gamma(double t) const noexcept;
  double GammaDot(double t) const noexcept;

  /// Moves barrier i of its kind (a person's body), translating at `velocity` (m/s).
  /// The barrier's row gains ∂B/∂t = −∂B/∂x·velocity, so that the tool keeps its
  /// distance from an obstacle that comes towards it (as fast as the speed limit lets
  /// it get away), not only from where the obstacle was. Real-time safe; i in range.
  void UpdateHalfSpace(int i, const HalfSpace& h, const Vec3& velocity = Vec3::Zero()) noexcept;
  void UpdateSphere(int i, const Sphere& s, const Vec3& velocity = Vec3::Zero()) noexcept;
  void UpdateCapsule(int i, const Capsule& c, const Vec3& velocity = Vec3::Zero()) noexcept;

  /// The safety barriers at x: values B_i and gradients ∂B_i/∂x (half-spaces first,
  /// then spheres, then capsules), for reports and tests. Returns how many there are.
  int Barriers(const Vec3& x, FixedVector<double, kMaxBarriers>& b,
               FixedVector<Vec3, kMaxBarriers>& grad) const noexcept;
  const MotionCounters& counters() const noexcept { return counters_; }
  const MotionConfig& config() const noexcept { return config_; }

 private:
  enum class Mode { kHold, kNominal, kReach };
  void BeginSwitch(double t);
  int SelectTarget(const Vec3& x) noexcept;
  // Adds the safety rows ∇B·w >= rhs - ∇B·base (w = the QP's velocity variable).
  template <class Qp>
  void AddSafetyRows(Qp& q, int first_row, const Vec3& x, const Vec3& base) noexcept;
  // Velocity bounds: the speed limit and the workspace's faces (offset by -base).
  template <class Qp>
  void SetBounds(Qp& q, const Vec3& x, const Vec3& base) const noexcept;
  StepStatus Command(const Vec3& x, const Quat& q, double t, Vec3& cmd, MotionOutput& out) noexcept;
  // ω_ref before the blend; sets the output's orientation fields.
  StepStatus AngularCommand(const Quat& q, double t, Vec3& w, MotionOutput& out) noexcept;
  double Shape(double t) const noexcept;     // γ / k: 1 at the start, 0 at t*
  double ShapeDot(double t) const noexcept;  // its derivative, 1/s

  MotionConfig config_;
  Mode mode_ = Mode::kHold;
  bool hold_at_point_ = false;  // the hold pulls back to hold_point_
  Vec3 hold_point_ = Vec3::Zero();
  const ds::NominalMotion* motion_ = nullptr;
  ReachTask reach_;
  Vec3 reach_velocity_ = Vec3::Zero();  // of the target, m/s
  // Of each safety barrier's obstacle, in the order of Barriers(), m/s.
  std::array<Vec3, kMaxBarriers> barrier_velocity_;
  double reach_start_ = 0.0, reach_deadline_ = 0.0, reach_k_ = 0.0;
  int last_index_ = -1;
  // Mixing.
  bool blending_ = false;
  double switch_time_ = 0.0;
  Vec3 switch_command_ = Vec3::Zero();
  Vec3 last_command_ = Vec3::Zero();
  bool relax_to_projection_ = false;  // this tick's command is only a wish: project it
  // QPs, set up once.
  qp::DenseQp<4, 1 + kMaxBarriers> clf_qp_;
  qp::DenseQp<3, 1 + kMaxBarriers> stl_qp_;
  qp::DenseQp<3, 1 + kMaxBarriers> projection_qp_;  // row 0: the STL row in a reach
  // Orientation.
  Vec3 nominal_w_ = Vec3::Zero();  // ω̂ of this tick's full-pose motion
  Quat held_orientation_ = Quat::Identity();
  Quat last_orientation_ = Quat::Identity();  // q of the last step
  bool capture_orientation_ = true;           // hold the orientation of the next step's q
  bool position_reached_ = false;
  double reach_k_angle_ = 0.0;
  Vec3 switch_w_ = Vec3::Zero(), last_w_ = Vec3::Zero();
  qp::DenseQp<4, 1> angular_clf_qp_;
  qp::DenseQp<3, 1> angular_stl_qp_, angular_projection_qp_;
  Vec3 angular_row_ = Vec3::Zero();
  double angular_lo_ = 0.0;
  bool angular_in_projection_ = false;
  Vec3 stl_row_ = Vec3::Zero();
  double stl_lo_ = 0.0;
  bool stl_in_projection_ = false;
  MotionCounters counters_;
};

}  // namespace rtlplan::motion
