#include "rtlplan/sim/kinematic_sim.h"

#include <Eigen/Cholesky>
#include <algorithm>

#include "desired_orientation.h"
#include "rtlplan/core/error.h"

namespace rtlplan::sim {

KinematicSim::KinematicSim(const KinematicSimConfig& config)
    : config_(config), panda_(config.tool_length) {
  RTLPLAN_THROW_UNLESS(config.damping > 0 && config.push_damping > 0 && config.contact_damping > 0,
                       config.damping, config.push_damping, config.contact_damping);
  Reset(control::PandaReadyPose());
}

void KinematicSim::Reset(const control::Joint7& q) {
  state_ = PlantState{};
  state_.q = q;
  pose_ = panda_.Kinematics(q);
  state_.x = pose_.position;
  state_.rotation = pose_.rotation;
  state_.rotation_desired = pose_.rotation;
  desired_ = Quat(pose_.rotation).normalized();
}

void KinematicSim::Step(const PlantCommand& command, double dt) noexcept {
  const control::PandaLimits& limits = panda_.limits();
  const control::PandaPose& pose = pose_;  // at the current q (kept from the last step)
  // The desired orientation moves first (held exactly while ω_ref = 0).
  const Vec3 omega_ref = detail::FiniteOr0(command.omega_ref);
  if (detail::TurnBy(desired_, omega_ref, dt, pose.rotation))
    state_.rotation_desired = desired_.toRotationMatrix();
  // The tool's velocity: the command, plus what a push does against the damping.
  Vec3 v = command.x_ref_dot + command.push_force / config_.push_damping;
  // Surfaces stop it; the blocked speed becomes the contact force.
  state_.contact_force.setZero();
  state_.contact_surface = -1;
  for (std::size_t i = 0; i < surfaces_.size(); ++i) {
    const double d = surfaces_[i].distance(pose.position);
    if (d > config_.contact_tolerance) continue;
    const Vec3 n = surfaces_[i].normal(pose.position);
    const double vn = v.dot(n);
    if (vn < 0.0) {
      state_.contact_force += config_.contact_damping * (-vn) * n;
      v -= vn * n;
    }
    if (d < 0.0) v -= d / dt * n;  // back out of a penetration (curved surfaces)
    state_.contact_surface = static_cast<int>(i);
  }
  // What the impedance would exert to hold the command: into the surfaces, against the push.
  state_.command_force = -state_.contact_force - command.push_force;
  // Resolved rate with damped least squares, tracking R_d.
  Vec6 twist;
  twist << v,
      omega_ref + config_.orientation_gain *
                      control::RotationVector(state_.rotation_desired * pose.rotation.transpose());
  const Mat67& j = pose.jacobian;
  const Mat6 jjt = j * j.transpose() + config_.damping * config_.damping * Mat6::Identity();
  control::Joint7 dq = j.transpose() * jjt.ldlt().solve(twist);
  // Within the joint velocity limits (the direction kept), then the position limits.
  double scale = 1.0;
  for (int i = 0; i < 7; ++i)
    scale = std::min(scale, limits.dq_max[i] / std::max(1e-12, std::abs(dq[i])));
  dq *= scale;
  state_.at_joint_limit = false;
  for (int i = 0; i < 7; ++i) {
    const double lo = limits.q_min[i] + config_.joint_margin,
                 hi = limits.q_max[i] - config_.joint_margin;
    double qi = state_.q[i] + dq[i] * dt;
    if (qi < lo || qi > hi) {
      qi = std::clamp(qi, lo, hi);
      state_.at_joint_limit = true;
    }
    dq[i] = (qi - state_.q[i]) / dt;
    state_.q[i] = qi;
  }
  state_.dq = dq;
  const Vec3 before = pose_.position;
  pose_ = panda_.Kinematics(state_.q);
  state_.x_dot = (pose_.position - before) / dt;
  state_.x = pose_.position;
  state_.rotation = pose_.rotation;
  state_.t += dt;
}

}  // namespace rtlplan::sim
