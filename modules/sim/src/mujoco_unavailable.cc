// Builds without MuJoCo: the kinematic plant only.
#include <stdexcept>

#include "rtlplan/sim/mujoco_sim.h"

namespace rtlplan::sim {

bool MujocoAvailable() noexcept { return false; }

struct MujocoSim::Impl {};

MujocoSim::MujocoSim(const World&, const MujocoSimConfig&) {
  throw std::runtime_error(
      "this build has no MuJoCo backend: install libmujoco-dev (scripts/install-deps does) and "
      "reconfigure, or use plant: kinematic");
}
MujocoSim::~MujocoSim() = default;
void MujocoSim::Reset(const control::Joint7&) {}
void MujocoSim::Step(const PlantCommand&, double) noexcept {}
void MujocoSim::SitePose(const control::Joint7&, Vec3&, Mat3&) {}

}  // namespace rtlplan::sim
