// The MuJoCo plant (compiled only when MuJoCo is found).
#include "rtlplan/sim/mujoco_sim.h"

#include <mujoco/mujoco.h>

#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "desired_orientation.h"

namespace rtlplan::sim {

bool MujocoAvailable() noexcept { return true; }

struct MujocoSim::Impl {
  mjModel* model = nullptr;
  mjData* data = nullptr;
  int site = -1, tool_body = -1, pad = -1;
  std::vector<int> surface_geoms;
  control::PassiveDsController controller;
  control::PandaLimits limits = control::PandaDefaultLimits();
  Quat desired = Quat::Identity();  // R_d
  control::Joint7 posture = control::Joint7::Zero();
  std::vector<mjtNum> jacp, jacr, mass;
  explicit Impl(const MujocoSimConfig& c) : controller(c.gains) {}
  ~Impl() {
    if (data) mj_deleteData(data);
    if (model) mj_deleteModel(model);
  }
};

MujocoSim::MujocoSim(const World& world, const MujocoSimConfig& config)
    : impl_(std::make_unique<Impl>(config)) {
  const std::string xml = MakeMjcf(world, config);
  // MuJoCo 2.2 reads models from files or a virtual file system.
  auto vfs = std::make_unique<mjVFS>();  // large: not on the stack
  mj_defaultVFS(vfs.get());
  if (mj_makeEmptyFileVFS(vfs.get(), "rtlplan.xml", static_cast<int>(xml.size())) != 0)
    throw std::runtime_error("MuJoCo: cannot create the model file in its VFS");
  const int slot = mj_findFileVFS(vfs.get(), "rtlplan.xml");
  std::memcpy(vfs->filedata[slot], xml.data(), xml.size());
  char error[1000] = "";
  impl_->model = mj_loadXML("rtlplan.xml", vfs.get(), error, sizeof(error));
  mj_deleteVFS(vfs.get());
  if (!impl_->model)
    throw std::runtime_error(std::string("MuJoCo could not load our MJCF: ") + error);
  impl_->data = mj_makeData(impl_->model);
  impl_->site = mj_name2id(impl_->model, mjOBJ_SITE, "tcp");
  impl_->tool_body = mj_name2id(impl_->model, mjOBJ_BODY, "tool");
  impl_->pad = mj_name2id(impl_->model, mjOBJ_GEOM, "pad");
  for (int i = 0;; ++i) {
    const int g = mj_name2id(impl_->model, mjOBJ_GEOM, ("surface" + std::to_string(i)).c_str());
    if (g < 0) break;
    impl_->surface_geoms.push_back(g);
  }
  impl_->jacp.resize(static_cast<std::size_t>(3 * impl_->model->nv));
  impl_->jacr.resize(static_cast<std::size_t>(3 * impl_->model->nv));
  impl_->mass.resize(static_cast<std::size_t>(impl_->model->nv * impl_->model->nv));
  Reset(control::PandaReadyPose());
}

MujocoSim::~MujocoSim() = default;

void MujocoSim::Reset(const control::Joint7& q) {
  mjModel* m = impl_->model;
  mjData* d = impl_->data;
  mj_resetData(m, d);
  for (int i = 0; i < 7; ++i) d->qpos[i] = q[i];
  mj_forward(m, d);
  state_ = PlantState{};
  state_.q = q;
  for (int r = 0; r < 3; ++r) {
    state_.x[r] = d->site_xpos[3 * impl_->site + r];
    for (int c = 0; c < 3; ++c) state_.rotation(r, c) = d->site_xmat[9 * impl_->site + 3 * r + c];
  }
  state_.rotation_desired = state_.rotation;
  impl_->desired = Quat(state_.rotation).normalized();
  impl_->posture = q;
  // Start with gravity compensated, so the torque-rate limit does not let it sag.
  control::Joint7 bias;
  for (int i = 0; i < 7; ++i) bias[i] = d->qfrc_bias[i];
  impl_->controller.Reset(bias);
}

void MujocoSim::SitePose(const control::Joint7& q, Vec3& position, Mat3& rotation) {
  mjData* d = impl_->data;
  for (int i = 0; i < 7; ++i) d->qpos[i] = q[i];
  mj_kinematics(impl_->model, d);
  for (int r = 0; r < 3; ++r) {
    position[r] = d->site_xpos[3 * impl_->site + r];
    for (int c = 0; c < 3; ++c) rotation(r, c) = d->site_xmat[9 * impl_->site + 3 * r + c];
  }
}

void MujocoSim::Step(const PlantCommand& command, double dt) noexcept {
  Impl& s = *impl_;
  mjModel* m = s.model;
  mjData* d = s.data;
  const int nv = m->nv;
  // The desired orientation moves first (held exactly while ω_ref = 0).
  const Vec3 omega_ref = detail::FiniteOr0(command.omega_ref);
  if (detail::TurnBy(s.desired, omega_ref, dt, state_.rotation))
    state_.rotation_desired = s.desired.toRotationMatrix();
  mj_step1(m, d);
  // The controller's inputs from the current state.
  control::PassiveDsController::Input in;
  for (int i = 0; i < 7; ++i) {
    in.q[i] = d->qpos[i];
    in.dq[i] = d->qvel[i];
    in.bias[i] = d->qfrc_bias[i];
  }
  mj_jacSite(m, d, s.jacp.data(), s.jacr.data(), s.site);
  mj_fullM(m, s.mass.data(), d->qM);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 7; ++c) {
      in.jacobian(r, c) = s.jacp[static_cast<std::size_t>(r * nv + c)];
      in.jacobian(r + 3, c) = s.jacr[static_cast<std::size_t>(r * nv + c)];
    }
  }
  for (int r = 0; r < 7; ++r)
    for (int c = 0; c < 7; ++c) in.mass(r, c) = s.mass[static_cast<std::size_t>(r * nv + c)];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) in.rotation(r, c) = d->site_xmat[9 * s.site + 3 * r + c];
  in.v_desired = command.x_ref_dot;
  in.rotation_desired = state_.rotation_desired;
  in.w_desired = omega_ref;
  in.q_nullspace = s.posture;
  const control::Joint7 tau = s.controller.Compute(in, dt);
  for (int i = 0; i < 7; ++i) d->ctrl[i] = tau[i];
  state_.command_force = s.controller.force();
  // A person's push on the tool.
  for (int k = 0; k < 3; ++k) d->xfrc_applied[6 * s.tool_body + k] = command.push_force[k];
  mj_step2(m, d);
  // The state after the step.
  for (int i = 0; i < 7; ++i) {
    state_.q[i] = d->qpos[i];
    state_.dq[i] = d->qvel[i];
  }
  mj_kinematics(m, d);
  mj_comPos(m, d);
  mj_jacSite(m, d, s.jacp.data(), s.jacr.data(), s.site);
  state_.x_dot.setZero();
  for (int r = 0; r < 3; ++r) {
    state_.x[r] = d->site_xpos[3 * s.site + r];
    for (int c = 0; c < 3; ++c) state_.rotation(r, c) = d->site_xmat[9 * s.site + 3 * r + c];
    for (int c = 0; c < 7; ++c)
      state_.x_dot[r] += s.jacp[static_cast<std::size_t>(r * nv + c)] * d->qvel[c];
  }
  // Contact: the pad's contacts, in the world frame.
  state_.contact_force.setZero();
  state_.contact_surface = -1;
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    if (con.geom1 != s.pad && con.geom2 != s.pad) continue;
    const int other = con.geom1 == s.pad ? con.geom2 : con.geom1;
    mjtNum f[6];
    mj_contactForce(m, d, c, f);
    // f is in the contact frame (rows of con.frame); the force on geom2 from geom1
    // is +f along the frame, so on the pad it is ± that.
    Vec3 world = Vec3::Zero();
    for (int k = 0; k < 3; ++k)
      for (int r = 0; r < 3; ++r) world[r] += con.frame[3 * k + r] * f[k];
    state_.contact_force += con.geom2 == s.pad ? world : Vec3(-world);
    for (std::size_t i = 0; i < s.surface_geoms.size(); ++i)
      if (s.surface_geoms[i] == other) state_.contact_surface = static_cast<int>(i);
  }
  state_.at_joint_limit = false;
  for (int i = 0; i < 7; ++i)
    state_.at_joint_limit = state_.at_joint_limit || state_.q[i] <= s.limits.q_min[i] + 1e-3 ||
                            state_.q[i] >= s.limits.q_max[i] - 1e-3;
  state_.t += dt;
}

}  // namespace rtlplan::sim
