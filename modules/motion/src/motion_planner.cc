#include "rtlplan/motion/motion_planner.h"

#include <algorithm>
#include <cmath>

#include "rtlplan/core/error.h"

namespace rtlplan::motion {

MotionPlanner::MotionPlanner(MotionConfig config)
    : config_(std::move(config)), clf_qp_(4, 1), stl_qp_(3, 1), projection_qp_(3, 0) {
  RTLPLAN_THROW_UNLESS(config_.alpha > 0.0, config_.alpha);
  RTLPLAN_THROW_UNLESS(config_.lambda > 0.0, config_.lambda);
  RTLPLAN_THROW_UNLESS(config_.barrier_gain > 0.0, config_.barrier_gain);
  RTLPLAN_THROW_UNLESS(config_.max_speed > 0.0, config_.max_speed);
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
  last_index_ = -1;
}

void MotionPlanner::SetNominal(const ds::NominalMotion* motion, double t) {
  RTLPLAN_THROW_UNLESS(motion != nullptr && !motion->reference().position.empty(), motion);
  BeginSwitch(t);
  mode_ = Mode::kNominal;
  motion_ = motion;
}

void MotionPlanner::SetReach(const ReachTask& task, const Vec3& x, double t) {
  RTLPLAN_THROW_UNLESS(task.epsilon > 0.0, task.epsilon);
  RTLPLAN_THROW_UNLESS(task.deadline > 0.0 || task.speed > 0.0, task.deadline, task.speed);
  BeginSwitch(t);
  mode_ = Mode::kReach;
  reach_ = task;
  reach_velocity_.setZero();
  reach_start_ = t;
  const double d = (x - task.target).norm();
  reach_deadline_ = task.deadline > 0.0 ? task.deadline : std::max(1e-3, d / task.speed);
  RTLPLAN_THROW_UNLESS(task.tightening > 0.0 && task.tightening <= 1.0, task.tightening);
  RTLPLAN_THROW_UNLESS(task.disturbance >= 0.0 && task.disturbance < config_.max_speed,
                       task.disturbance, config_.max_speed);
  reach_k_ = std::max(0.0, d - task.tightening * task.epsilon + task.margin);
}

void MotionPlanner::UpdateReachTarget(const Vec3& target, const Vec3& velocity) noexcept {
  reach_.target = target;
  reach_velocity_ = velocity;
}

void MotionPlanner::SetHold(double t) {
  BeginSwitch(t);
  mode_ = Mode::kHold;
}

double MotionPlanner::Gamma(double t) const noexcept {
  if (t >= reach_deadline_) return 0.0;
  if (reach_.linear) return reach_k_ * (1.0 - t / reach_deadline_);
  const double tau = reach_.time_constant;
  const double end = std::exp(-reach_deadline_ / tau);
  return std::max(0.0, reach_k_ * (std::exp(-t / tau) - end) / (1.0 - end));
}

double MotionPlanner::GammaDot(double t) const noexcept {
  if (t >= reach_deadline_) return 0.0;
  if (reach_.linear) return -reach_k_ / reach_deadline_;
  const double tau = reach_.time_constant;
  const double end = std::exp(-reach_deadline_ / tau);
  return -reach_k_ * std::exp(-t / tau) / (tau * (1.0 - end));
}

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
    q.a.row(r).setZero();
    q.a.row(r).head(3) = grad.transpose();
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

StepStatus MotionPlanner::Command(const Vec3& x, double t, Vec3& cmd, MotionOutput& out) noexcept {
  const int first_safety = 1;
  if (mode_ == Mode::kNominal) {
    const Vec3 f = motion_->Velocity(x);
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
    out.reached = d.norm() <= reach_.epsilon;
    // The blend of a switch must keep the tube too: the row goes to the projection.
    stl_row_ = q.a.row(0).transpose();
    stl_lo_ = q.lo[0];
    stl_in_projection_ = !out.reached;
    if (out.reached) {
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
  return StepStatus::kOk;
}

StepStatus MotionPlanner::Step(const Vec3& x, double t, MotionOutput& out) noexcept {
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
  relax_to_projection_ = false;
  stl_in_projection_ = false;
  StepStatus status = Command(x, t, cmd, out);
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
  const bool project = mode_ == Mode::kHold || out.reached || relax_to_projection_;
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
  return status;
}

}  // namespace rtlplan::motion
