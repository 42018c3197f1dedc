#include "rtlplan/motion/motion_planner.h"

#include <algorithm>
#include <cmath>

#include "rtlplan/core/error.h"

namespace rtlplan::motion {

MotionPlanner::MotionPlanner(MotionConfig config)
    : config_(std::move(config)),
      clf_qp_(4, 1),
      stl_qp_(3, 1),
      projection_qp_(3, 0),
      angular_clf_qp_(4, 1),
      angular_stl_qp_(3, 1),
      angular_projection_qp_(3, 1) {
  RTLPLAN_THROW_UNLESS(config_.alpha > 0.0, config_.alpha);
  RTLPLAN_THROW_UNLESS(config_.lambda > 0.0, config_.lambda);
  RTLPLAN_THROW_UNLESS(config_.barrier_gain > 0.0, config_.barrier_gain);
  RTLPLAN_THROW_UNLESS(config_.max_speed > 0.0, config_.max_speed);
  RTLPLAN_THROW_UNLESS(config_.orientation_alpha > 0.0, config_.orientation_alpha);
  RTLPLAN_THROW_UNLESS(config_.max_angular_speed > 0.0, config_.max_angular_speed);
  RTLPLAN_THROW_UNLESS(config_.orientation_gain > 0.0, config_.orientation_gain);
  RTLPLAN_THROW_UNLESS(config_.mixing_duration >= 0.0, config_.mixing_duration);
  RTLPLAN_THROW_UNLESS(
      config_.barrier_robustness >= 0.0 && config_.barrier_robustness < config_.max_speed,
      config_.barrier_robustness);
  const std::size_t barriers =
      config_.half_spaces.size() + config_.spheres.size() + config_.capsules.size();
  RTLPLAN_THROW_UNLESS((config_.workspace.min.array() < config_.workspace.max.array()).all(),
                       config_.workspace.min.transpose(), config_.workspace.max.transpose());
  RTLPLAN_THROW_UNLESS(barriers <= static_cast<std::size_t>(kMaxBarriers), barriers, kMaxBarriers);
  barrier_velocity_.fill(Vec3::Zero());
  for (HalfSpace& h : config_.half_spaces) {
    RTLPLAN_THROW_UNLESS(h.normal.norm() > 0.0, h.normal.norm());
    h.normal.normalize();
  }
  const int m = static_cast<int>(barriers);
  clf_qp_.Resize(4, 1 + m);
  stl_qp_.Resize(3, 1 + m);
  projection_qp_.Resize(3, 1 + m);
}

void MotionPlanner::BeginSwitch(double t) {
  blending_ = config_.mixing_duration > 0.0 && counters_.steps > 0;
  switch_time_ = t;
  switch_command_ = last_command_;
  switch_w_ = last_w_;
  last_index_ = -1;
  capture_orientation_ = true;
}

void MotionPlanner::SetNominal(const ds::NominalMotion* motion, double t) {
  RTLPLAN_THROW_UNLESS(motion != nullptr && !motion->reference().position.empty(), motion);
  BeginSwitch(t);
  mode_ = Mode::kNominal;
  motion_ = motion;
}

void MotionPlanner::SetReach(const ReachTask& task, const Vec3& x, double t) {
  SetReach(task, x, last_orientation_, t);
}

void MotionPlanner::SetReach(const ReachTask& task, const Vec3& x, const Quat& q, double t) {
  RTLPLAN_THROW_UNLESS(task.epsilon > 0.0, task.epsilon);
  RTLPLAN_THROW_UNLESS(!task.orient || (task.angle_tolerance > 0.0 && task.angle_margin >= 0.0 &&
                                        task.orientation.coeffs().allFinite() &&
                                        task.orientation.norm() > 1e-6 && task.angular_speed > 0.0),
                       task.angle_tolerance, task.angle_margin, task.orientation.norm(),
                       task.angular_speed);
  RTLPLAN_THROW_UNLESS(task.deadline > 0.0 || task.speed > 0.0, task.deadline, task.speed);
  BeginSwitch(t);
  mode_ = Mode::kReach;
  reach_ = task;
  reach_velocity_.setZero();
  reach_start_ = t;
  const double d = (x - task.target).norm();
  const double angle =
      task.orient ? OrientationError(task.orientation.normalized(), q.normalized()).norm() : 0.0;
  // From the speeds: long enough for the distance and for the turn, and at least the
  // switch's blend (the previous command fades out over it: a reach started 3 cm short of
  // its target while the tool moved away at speed missed a 0.17 s t* by a millimetre).
  reach_deadline_ =
      task.deadline > 0.0
          ? task.deadline
          : std::max({config_.mixing_duration, d / task.speed, angle / task.angular_speed});
  RTLPLAN_THROW_UNLESS(task.tightening > 0.0 && task.tightening <= 1.0, task.tightening);
  RTLPLAN_THROW_UNLESS(task.disturbance >= 0.0 && task.disturbance < config_.max_speed,
                       task.disturbance, config_.max_speed);
  reach_k_ = std::max(0.0, d - task.tightening * task.epsilon + task.margin);
  if (task.orient) {
    reach_.orientation.normalize();
    reach_k_angle_ =
        std::max(0.0, angle - task.tightening * task.angle_tolerance + task.angle_margin);
  }
}

void MotionPlanner::UpdateReachTarget(const Vec3& target, const Vec3& velocity) noexcept {
  reach_.target = target;
  reach_velocity_ = velocity;
}

void MotionPlanner::SetHold(double t) {
  BeginSwitch(t);
  mode_ = Mode::kHold;
  hold_at_point_ = false;
}

void MotionPlanner::SetHold(double t, const Vec3& at) {
  BeginSwitch(t);
  mode_ = Mode::kHold;
  hold_at_point_ = true;
  hold_point_ = at;
}

double MotionPlanner::Shape(double t) const noexcept {
  if (t >= reach_deadline_) return 0.0;
  if (reach_.linear) return 1.0 - t / reach_deadline_;
  const double tau = reach_.time_constant;
  const double end = std::exp(-reach_deadline_ / tau);
  return std::max(0.0, (std::exp(-t / tau) - end) / (1.0 - end));
}

double MotionPlanner::ShapeDot(double t) const noexcept {
  if (t >= reach_deadline_) return 0.0;
  if (reach_.linear) return -1.0 / reach_deadline_;
  const double tau = reach_.time_constant;
  const double end = std::exp(-reach_deadline_ / tau);
  return -std::exp(-t / tau) / (tau * (1.0 - end));
}

double MotionPlanner::Gamma(double t) const noexcept { return reach_k_ * Shape(t); }
double MotionPlanner::GammaDot(double t) const noexcept { return reach_k_ * ShapeDot(t); }

// Closest sample near the previous one, plus the look-ahead; wraps or holds at the end.
int MotionPlanner::SelectTarget(const Vec3& x) noexcept {
  const ds::Reference& ref = motion_->reference();
  const int n = static_cast<int>(ref.position.size());
  int best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  if (last_index_ < 0) {
    for (int i = 0; i < n; ++i) {
      const double d = (ref.position[i] - x).squaredNorm();
      if (d < best_d) {
        best_d = d;
        best = i;
      }
    }
  } else {
    const int w = std::max(3, n / 10);
    // The window last − w … last + w, wrapped without a division per sample.
    int i = last_index_ - w;
    if (ref.periodic) {
      i %= n;
      if (i < 0) i += n;
    }
    for (int o = -w; o <= w; ++o, ++i) {
      if (ref.periodic) {
        if (i >= n) i -= n;
      } else if (i < 0 || i >= n) {
        continue;
      }
      const double d = (ref.position[i] - x).squaredNorm();
      if (d < best_d) {
        best_d = d;
        best = i;
      }
    }
  }
  last_index_ = best;
  const int j = best + ref.look_ahead;
  return ref.periodic ? j % n : std::min(j, n - 1);
}

namespace {
// Which safety rows (from `first` on) are at their bound in the QP's solution.
template <class Qp>
std::uint32_t ActiveBarriers(const Qp& q, int first) noexcept {
  std::uint32_t mask = 0;
  for (int k = 0; k < q.num_active(); ++k) {
    const int src = q.active(k);
    if (src >= first && src < q.num_rows()) mask |= std::uint32_t{1} << (src - first);
  }
  return mask;
}
}  // namespace

namespace {

// The closest point to x on the segment a–b.
Vec3 Closest(const Capsule& c, const Vec3& x) noexcept {
  const Vec3 d = c.b - c.a;
  const double len2 = d.squaredNorm();
  const double s = len2 > 0 ? std::clamp((x - c.a).dot(d) / len2, 0.0, 1.0) : 0.0;
  return c.a + s * d;
}

}  // namespace

void MotionPlanner::UpdateHalfSpace(int i, const HalfSpace& h, const Vec3& velocity) noexcept {
  config_.half_spaces[static_cast<std::size_t>(i)] = h;
  barrier_velocity_[static_cast<std::size_t>(i)] = velocity;
}
void MotionPlanner::UpdateSphere(int i, const Sphere& s, const Vec3& velocity) noexcept {
  config_.spheres[static_cast<std::size_t>(i)] = s;
  barrier_velocity_[config_.half_spaces.size() + static_cast<std::size_t>(i)] = velocity;
}
void MotionPlanner::UpdateCapsule(int i, const Capsule& c, const Vec3& velocity) noexcept {
  config_.capsules[static_cast<std::size_t>(i)] = c;
  barrier_velocity_[config_.half_spaces.size() + config_.spheres.size() +
                    static_cast<std::size_t>(i)] = velocity;
}

template <class Qp>
void MotionPlanner::SetBounds(Qp& q, const Vec3& x, const Vec3& base) const noexcept {
  const double vmax = config_.max_speed, gamma = config_.barrier_gain;
  for (int i = 0; i < 3; ++i) {
    const double lo = std::max(-vmax, -gamma * (x[i] - config_.workspace.min[i]));
    const double hi = std::min(vmax, gamma * (config_.workspace.max[i] - x[i]));
    q.lb[i] = std::min(lo, hi) - base[i];
    q.ub[i] = hi - base[i];
  }
}

int MotionPlanner::Barriers(const Vec3& x, FixedVector<double, kMaxBarriers>& b,
                            FixedVector<Vec3, kMaxBarriers>& grad) const noexcept {
  b.clear();
  grad.clear();
  for (const HalfSpace& h : config_.half_spaces) {
    b.push_back(h.normal.dot(x) - h.offset);
    grad.push_back(h.normal);
  }
  for (const Sphere& s : config_.spheres) {
    b.push_back((x - s.center).squaredNorm() - s.radius * s.radius);
    grad.push_back(2.0 * (x - s.center));
  }
  for (const Capsule& c : config_.capsules) {
    const Vec3 d = x - Closest(c, x);
    b.push_back(d.squaredNorm() - c.radius * c.radius);
    grad.push_back(2.0 * d);
  }
  return static_cast<int>(b.size());
}

template <class Qp>
void MotionPlanner::AddSafetyRows(Qp& q, int first_row, const Vec3& x, const Vec3& base) noexcept {
  const double gamma = config_.barrier_gain;
  int r = first_row;
  auto row = [&](const Vec3& grad, double b) {
    // The row is written once, whole: zeroing it and then writing its head is what GCC 12's
    // loop distribution (-O3) reordered, leaving the gradient zeroed (docs/architecture.md
    // §10).
    typename Qp::Vec whole = Qp::Vec::Zero();
    whole.template head<3>() = grad;
    q.a.row(r) = whole.transpose();
    // ∂B/∂x·v + ∂B/∂t >= −γ B + ‖∂B/∂x‖ δ_s with ∂B/∂t = −∂B/∂x·(the obstacle's velocity).
    q.lo[r] = -gamma * b - grad.dot(base) +
              grad.dot(barrier_velocity_[static_cast<std::size_t>(r - first_row)]) +
              grad.norm() * config_.barrier_robustness;
    q.hi[r] = qp::kInf;
    ++r;
  };
  for (const HalfSpace& h : config_.half_spaces) row(h.normal, h.normal.dot(x) - h.offset);
  for (const Sphere& s : config_.spheres) {
    row(2.0 * (x - s.center), (x - s.center).squaredNorm() - s.radius * s.radius);
  }
  for (const Capsule& c : config_.capsules) {
    const Vec3 d = x - Closest(c, x);
    row(2.0 * d, d.squaredNorm() - c.radius * c.radius);
  }
}

StepStatus MotionPlanner::Command(const Vec3& x, const Quat& qt, double t, Vec3& cmd,
                                  MotionOutput& out) noexcept {
  const int first_safety = 1;
  if (mode_ == Mode::kNominal) {
    Vec3 f;
    motion_->Twist(x, qt, f, nominal_w_);
    const int j = SelectTarget(x);
    const ds::Reference& ref = motion_->reference();
    const Vec3& xs = ref.position[j];
    const Vec3& xs_dot = ref.velocity[j];
    const Vec3 e = x - xs;
    const double v = e.squaredNorm();
    out.target = xs;
    out.target_index = j;
    out.lyapunov = v;
    auto& q = clf_qp_;
    q.h << 2, 2, 2, 2 * config_.lambda;
    q.g.setZero();
    q.a.row(0) << 2 * e.x(), 2 * e.y(), 2 * e.z(), -1.0;
    q.lo[0] = -qp::kInf;
    q.hi[0] = -config_.alpha * v - 2.0 * e.dot(f - xs_dot);
    AddSafetyRows(q, first_safety, x, f);
    SetBounds(q, x, f);
    q.lb[3] = 0.0;
    q.ub[3] = qp::kInf;
    out.qp_status = q.Solve();
    if (out.qp_status != qp::SolveStatus::kSolved) return StepStatus::kFallback;
    cmd = f + q.x.head<3>();
    out.eta = q.x[3];
    out.active = q.num_active();
    out.active_barriers = ActiveBarriers(q, first_safety);
    return out.eta > 1e-9 ? StepStatus::kRelaxed : StepStatus::kOk;
  }
  if (mode_ == Mode::kReach) {
    const double tau = t - reach_start_;
    const double g = Gamma(tau), gd = GammaDot(tau);
    const Vec3 d = x - reach_.target;
    const double radius = reach_.tightening * reach_.epsilon + g;
    const double b = radius * radius - d.squaredNorm();
    out.stl_barrier = b;
    out.deadline = reach_deadline_;
    out.target = reach_.target;
    auto& q = stl_qp_;
    q.h.setConstant(2.0);
    q.g.setZero();
    q.a.row(0) = (-2.0 * d).transpose();  // ∂B/∂x · v + ∂B/∂t >= -γ B
    q.lo[0] = -config_.barrier_gain * b - 2.0 * radius * gd - 2.0 * d.dot(reach_velocity_) +
              2.0 * d.norm() * reach_.disturbance;
    q.hi[0] = qp::kInf;
    AddSafetyRows(q, first_safety, x, Vec3::Zero());
    SetBounds(q, x, Vec3::Zero());
    position_reached_ = d.norm() <= reach_.epsilon;
    // The blend of a switch must keep the tube too: the row goes to the projection.
    stl_row_ = q.a.row(0).transpose();
    stl_lo_ = q.lo[0];
    stl_in_projection_ = !position_reached_;
    if (position_reached_) {
      // Satisfied: settle on the target (a gentle pull, projected onto safety below).
      cmd = reach_velocity_ - config_.barrier_gain * d;
      return StepStatus::kOk;
    }
    out.qp_status = q.Solve();
    if (out.qp_status == qp::SolveStatus::kSolved) {
      cmd = q.x.head<3>();
      out.active = q.num_active();
      out.active_barriers = ActiveBarriers(q, first_safety);
      return StepStatus::kOk;
    }
    // The tube shrinks faster than the speed limit allows: head for the target as fast
    // as allowed (safety still enforced by the projection in Step) and report it.
    cmd = ClampNorm(-1e3 * d, config_.max_speed);
    relax_to_projection_ = true;
    stl_in_projection_ = false;  // it cannot hold: safety only
    return StepStatus::kRelaxed;
  }
  cmd.setZero();
  if (hold_at_point_) {  // back to where it was chosen (after a push), safety kept
    const Vec3 e = x - hold_point_;
    out.target = hold_point_;
    out.lyapunov = e.squaredNorm();
    cmd = ClampNorm(-config_.barrier_gain * e, config_.max_speed);
  }
  return StepStatus::kOk;
}

StepStatus MotionPlanner::Step(const Vec3& x, double t, MotionOutput& out) noexcept {
  return Step(x, held_orientation_, t, out);
}

StepStatus MotionPlanner::Step(const Vec3& x, const Quat& q_in, double t,
                               MotionOutput& out) noexcept {
  const Quat rot = q_in.normalized();
  last_orientation_ = rot;
  const bool pose_motion = mode_ == Mode::kNominal && motion_->full_pose();
  if (capture_orientation_) {
    // A behaviour without an orientation holds the one the tool has when the blend of
    // its switch is over: until then the blend fades the previous ω out, and the tool
    // turns on a little; holding where it was at the switch would turn it back.
    if (!pose_motion && !(mode_ == Mode::kReach && reach_.orient)) held_orientation_ = rot;
    if (!blending_) capture_orientation_ = false;
  }
  ++counters_.steps;
  out.eta = 0.0;
  out.lyapunov = 0.0;     // set by a nominal motion's step, 0 otherwise
  out.stl_barrier = 0.0;  // set by a reach's step, 0 otherwise
  out.active = 0;
  out.active_barriers = 0;
  out.blending = false;
  out.qp_status = qp::SolveStatus::kSolved;
  out.barrier = std::numeric_limits<double>::infinity();
  for (const HalfSpace& h : config_.half_spaces)
    out.barrier = std::min(out.barrier, h.normal.dot(x) - h.offset);
  for (const Sphere& s : config_.spheres) {
    out.barrier = std::min(out.barrier, (x - s.center).squaredNorm() - s.radius * s.radius);
  }
  for (const Capsule& c : config_.capsules) {
    out.barrier = std::min(out.barrier, (x - Closest(c, x)).squaredNorm() - c.radius * c.radius);
  }
  for (int i = 0; i < 3; ++i) {
    out.barrier = std::min(
        out.barrier, std::min(x[i] - config_.workspace.min[i], config_.workspace.max[i] - x[i]));
  }
  Vec3 cmd = Vec3::Zero();
  out.reached = false;
  position_reached_ = false;
  relax_to_projection_ = false;
  stl_in_projection_ = false;
  nominal_w_.setZero();
  StepStatus status = Command(x, rot, t, cmd, out);
  if (status == StepStatus::kFallback) {
    if (out.qp_status == qp::SolveStatus::kIterationLimit) {
      ++counters_.iteration_limit;
    } else {
      ++counters_.infeasible;
    }
    cmd.setZero();
  } else if (status == StepStatus::kRelaxed) {
    ++counters_.relaxed;
  }
  // Hold and the blend of a switch: project onto the safety constraints (and, in a
  // reach, onto its STL constraint, so that mixing cannot cost the deadline).
  const bool project = mode_ == Mode::kHold || position_reached_ || relax_to_projection_;
  if (blending_ || project) {
    Vec3 want = cmd;
    if (blending_) {
      const double beta = std::clamp((t - switch_time_) / config_.mixing_duration, 0.0, 1.0);
      want = (1.0 - beta) * switch_command_ + beta * cmd;
      out.blending = beta < 1.0;
      if (beta >= 1.0) blending_ = false;
    }
    auto& q = projection_qp_;
    q.h.setOnes();
    q.g = -want;  // min ½|w - want|²
    q.a.row(0) = stl_row_.transpose();
    q.lo[0] = stl_in_projection_ ? stl_lo_ : -qp::kInf;
    q.hi[0] = qp::kInf;
    AddSafetyRows(q, 1, x, Vec3::Zero());
    SetBounds(q, x, Vec3::Zero());
    if (q.Solve() == qp::SolveStatus::kSolved) {
      cmd = q.x.head<3>();
    } else {
      ++counters_.infeasible;
      cmd.setZero();
      status = StepStatus::kFallback;
    }
  }
  out.x_ref_dot = cmd;
  last_command_ = cmd;
  // The orientation.
  Vec3 w = Vec3::Zero();
  const StepStatus angular = AngularCommand(rot, t, w, out);
  if (angular == StepStatus::kFallback) {
    // The orientation's QP failed (it has no hard row, so only by its iteration limit):
    // counted as the position's are; ω is the nominal one, within the speed limit.
    ++counters_.iteration_limit;
    status = StepStatus::kFallback;
  } else if (angular == StepStatus::kRelaxed && status == StepStatus::kOk) {
    status = StepStatus::kRelaxed;
    ++counters_.relaxed;
  }
  out.reached = mode_ == Mode::kReach && position_reached_ &&
                (!reach_.orient || out.orientation_error <= reach_.angle_tolerance);
  if (out.blending || angular_in_projection_) {
    Vec3 want = w;
    if (out.blending) {
      const double beta = std::clamp((t - switch_time_) / config_.mixing_duration, 0.0, 1.0);
      want = (1.0 - beta) * switch_w_ + beta * w;
    }
    auto& p = angular_projection_qp_;
    p.h.setOnes();
    p.g = -want;
    p.a.row(0) = angular_row_.transpose();
    p.lo[0] = angular_in_projection_ ? angular_lo_ : -qp::kInf;
    p.hi[0] = qp::kInf;
    p.lb.setConstant(-config_.max_angular_speed);
    p.ub.setConstant(config_.max_angular_speed);
    w = p.Solve() == qp::SolveStatus::kSolved ? Vec3(p.x)
                                              : ClampAbs(want, config_.max_angular_speed).eval();
  }
  out.omega_ref = w;
  last_w_ = w;
  return status;
}

StepStatus MotionPlanner::AngularCommand(const Quat& q, double t, Vec3& w,
                                         MotionOutput& out) noexcept {
  const double wmax = config_.max_angular_speed;
  angular_in_projection_ = false;
  out.orientation_barrier = 0.0;
  if (mode_ == Mode::kReach && reach_.orient) {
    const Vec3 e = OrientationError(reach_.orientation, q);
    const double tau = t - reach_start_;
    // The tube shrinks linearly, γ_R = k_R (1 − t/t_R) with t_R = 0.8 t*: at the rate
    // k_R/t_R, about 1.25 ω_u, and closed a fifth of t* early, so that a push near the end
    // does not cost the deadline. The exponential shape front-loads it at ~k_R/τ, which a
    // large turn cannot follow within the angular speed limit.
    const double t_r = 0.8 * reach_deadline_;
    const bool before = tau < t_r;
    const double shape = before ? 1.0 - tau / t_r : 0.0;
    const double shape_dot = before ? -1.0 / t_r : 0.0;
    const double radius = reach_.tightening * reach_.angle_tolerance + reach_k_angle_ * shape;
    const double b = radius * radius - e.squaredNorm();
    out.target_orientation = reach_.orientation;
    out.orientation_error = e.norm();
    out.orientation_barrier = b;
    if (out.orientation_error <= reach_.angle_tolerance) {
      w = ClampAbs(config_.orientation_gain * e, wmax);  // satisfied: settle on it
      return StepStatus::kOk;
    }
    // ∂B/∂t + ∂B/∂q·ω = 2 r γ̇_R + 2 eᵀω >= −γ_B B.
    auto& p = angular_stl_qp_;
    p.h.setConstant(2.0);
    p.g.setZero();
    p.a.row(0) = (2.0 * e).transpose();
    p.lo[0] = -config_.barrier_gain * b - 2.0 * radius * reach_k_angle_ * shape_dot;
    p.hi[0] = qp::kInf;
    p.lb.setConstant(-wmax);
    p.ub.setConstant(wmax);
    angular_row_ = 2.0 * e;
    angular_lo_ = p.lo[0];
    if (p.Solve() == qp::SolveStatus::kSolved) {
      w = p.x;
      angular_in_projection_ = out.blending;  // the blend keeps the tube
      return StepStatus::kOk;
    }
    // Turning as fast as allowed cannot keep the tube: turn towards it at the limit.
    w = ClampAbs(1e3 * e, wmax);
    return StepStatus::kRelaxed;
  }
  Quat target = held_orientation_;
  Vec3 w_target = Vec3::Zero();
  if (mode_ == Mode::kNominal && motion_->full_pose()) {
    const ds::Reference& ref = motion_->reference();
    target = ref.orientation[static_cast<std::size_t>(out.target_index)];
    w_target = ref.angular_velocity[static_cast<std::size_t>(out.target_index)];
  }
  const Vec3 e = OrientationError(target, q);
  const double v = e.squaredNorm();
  out.target_orientation = target;
  out.orientation_error = std::sqrt(v);
  // Holding: the nominal field is the pull k_R e (what f̂'s gain is to a curve), so that
  // the CLF needs no relaxation near the target (λη² is cheaper than ‖u‖² there).
  if (!(mode_ == Mode::kNominal && motion_->full_pose())) nominal_w_ = config_.orientation_gain * e;
  // dV_R/dt = 2eᵀ(ω* − ω̂ − u) <= −α_R V_R + η.
  auto& p = angular_clf_qp_;
  p.h << 2, 2, 2, 2 * config_.lambda;
  p.g.setZero();
  p.a.row(0) << -2 * e.x(), -2 * e.y(), -2 * e.z(), -1.0;
  p.lo[0] = -qp::kInf;
  p.hi[0] = -config_.orientation_alpha * v - 2.0 * e.dot(w_target - nominal_w_);
  for (int i = 0; i < 3; ++i) {
    p.lb[i] = -wmax - nominal_w_[i];
    p.ub[i] = wmax - nominal_w_[i];
  }
  p.lb[3] = 0.0;
  p.ub[3] = qp::kInf;
  if (p.Solve() != qp::SolveStatus::kSolved) {
    w = ClampAbs(nominal_w_, wmax);
    return StepStatus::kFallback;
  }
  w = nominal_w_ + p.x.head<3>();
  return p.x[3] > 1e-9 && mode_ == Mode::kNominal && motion_->full_pose() ? StepStatus::kRelaxed
                                                                          : StepStatus::kOk;
}

}  // namespace rtlplan::motion
