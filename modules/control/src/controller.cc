#include "rtlplan/control/controller.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>

#include "rtlplan/core/error.h"

namespace rtlplan::control {

PassiveDsController::PassiveDsController(const PassiveDsGains& gains, const PandaLimits& limits)
    : gains_(gains), limits_(limits) {
  RTLPLAN_THROW_UNLESS(gains.lambda0 > 0 && gains.lambda1 > 0, gains.lambda0, gains.lambda1);
  RTLPLAN_THROW_UNLESS(gains.rot_stiffness >= 0 && gains.rot_damping >= 0, gains.rot_stiffness,
                       gains.rot_damping);
}

Mat3 PassiveDsController::Damping(const Vec3& v) const noexcept {
  const double n = v.norm();
  if (n < 1e-6) return gains_.lambda1 * Mat3::Identity();
  // Q = [e1 e2 e3], e1 along v; D = λ1 I + (λ0 − λ1) e1 e1ᵀ.
  const Vec3 e1 = v / n;
  return gains_.lambda1 * Mat3::Identity() +
         (gains_.lambda0 - gains_.lambda1) * e1 * e1.transpose();
}

Joint7 PassiveDsController::Compute(const Input& in, double dt) noexcept {
  const Vec6 twist = in.jacobian * in.dq;
  const Vec3 v = twist.head<3>(), w = twist.tail<3>();
  // Linear: damping aligned with the desired velocity.
  force_ = Damping(in.v_desired) * (in.v_desired - v);
  // Angular: track the desired orientation and its angular velocity.
  const Vec3 e_rot = RotationVector(in.rotation_desired * in.rotation.transpose());
  const Vec3 torque = gains_.rot_stiffness * e_rot + gains_.rot_damping * (in.w_desired - w);
  Vec6 wrench;
  wrench << force_, torque;
  Joint7 tau = in.jacobian.transpose() * wrench + in.bias;
  // Null space: the posture, without disturbing the task (dynamically consistent).
  const Eigen::LLT<Mat7> llt(in.mass);
  const Mat7 m_inv = llt.solve(Mat7::Identity());
  const Mat6 lambda_inv = in.jacobian * m_inv * in.jacobian.transpose();
  const Eigen::Matrix<double, 7, 6> j_bar =
      m_inv * in.jacobian.transpose() * lambda_inv.fullPivLu().inverse();
  const Mat7 null = Mat7::Identity() - in.jacobian.transpose() * j_bar.transpose();
  tau += null * (gains_.ns_stiffness * (in.q_nullspace - in.q) - gains_.ns_damping * in.dq);
  // Limits: torque rate, then magnitude.
  const double step = limits_.tau_rate_max * dt;
  for (int i = 0; i < 7; ++i) {
    if (!std::isfinite(tau[i])) tau[i] = last_tau_[i];
    tau[i] = std::clamp(tau[i], last_tau_[i] - step, last_tau_[i] + step);
    tau[i] = std::clamp(tau[i], -limits_.tau_max[i], limits_.tau_max[i]);
  }
  last_tau_ = tau;
  return tau;
}

namespace {

// The largest acceleration from which steps of jerk j·dt bring the acceleration to
// zero by the time a velocity error e has closed: the discrete form of √(2 j e),
// solving a² / (2j) + a·dt / 2 = e.
double BrakingAcceleration(double e, double j, double dt) {
  const double h = 0.5 * j * dt;
  return -h + std::sqrt(h * h + 2.0 * j * e);
}

// One jerk-limited sample towards `target` (norm <= v_max): advances the velocity
// v and its acceleration a (both 3-vectors, used for translation and rotation
// alike) within v_max, a_max and j_max. Returns whether a limit changed v.
bool JerkLimitedStep(const Vec3& target, double v_max, double a_max, double j_max, double dt,
                     Vec3& v, Vec3& a) noexcept {
  // Jerk-limited approach: the acceleration from which the jerk limit can still
  // bring it to zero exactly when the velocity error closes, √(2 j |e|), within a_max
  // and without passing the target this sample.
  const Vec3 e = target - v;
  const double en = e.norm();
  const Vec3 a_wanted =
      en < 1e-12 ? Vec3::Zero()
                 : Vec3(e / en * std::min({a_max, BrakingAcceleration(en, j_max, dt), en / dt}));
  const Vec3 a_next = a + ClampNorm(a_wanted - a, j_max * dt);
  Vec3 v_next = v + a_next * dt;
  if (en > 0 && (target - v_next).dot(e) < 0) v_next = target;  // numerical overshoot
  const bool limited = (v_next - target).squaredNorm() > 1e-18;
  v_next = ClampNorm(v_next, v_max);
  a = (v_next - v) / dt;  // what was actually used
  v = v_next;
  return limited;
}

}  // namespace

CommandShaper::CommandShaper(const ShaperConfig& config) : config_(config) {
  RTLPLAN_THROW_UNLESS(
      config.v_max > 0 && config.a_max > 0 && config.j_max > 0 && config.timeout > 0, config.v_max,
      config.a_max, config.j_max, config.timeout);
  RTLPLAN_THROW_UNLESS(config.w_max > 0 && config.dw_max > 0 && config.ddw_max > 0, config.w_max,
                       config.dw_max, config.ddw_max);
}

void CommandShaper::Reset() noexcept {
  wanted_ = v_ = a_ = Vec3::Zero();
  wanted_w_ = w_ = dw_ = Vec3::Zero();
  last_command_ = -1e300;
  watchdog_ = false;
}

void CommandShaper::Command(const Vec3& v, double t) noexcept { Command(v, Vec3::Zero(), t); }

void CommandShaper::Command(const Vec3& v, const Vec3& w, double t) noexcept {
  wanted_ = v.allFinite() ? v : Vec3::Zero();
  wanted_w_ = w.allFinite() ? w : Vec3::Zero();
  last_command_ = t;
}

Vec3 CommandShaper::Shape(double t, double dt) noexcept {
  const bool stale = t - last_command_ > config_.timeout;
  if (stale && !watchdog_) ++trips_;
  watchdog_ = stale;
  const Vec3 target_v = stale ? Vec3::Zero() : ClampNorm(wanted_, config_.v_max);
  const Vec3 target_w = stale ? Vec3::Zero() : ClampNorm(wanted_w_, config_.w_max);
  const bool limited_v =
      JerkLimitedStep(target_v, config_.v_max, config_.a_max, config_.j_max, dt, v_, a_);
  const bool limited_w =
      JerkLimitedStep(target_w, config_.w_max, config_.dw_max, config_.ddw_max, dt, w_, dw_);
  if (limited_v || limited_w) ++limited_;
  return v_;
}

}  // namespace rtlplan::control
