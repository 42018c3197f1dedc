// The MJCF of our Panda model (no MuJoCo needed to write it).
#include <cmath>
#include <sstream>

#include "rtlplan/sim/mujoco_sim.h"

namespace rtlplan::sim {

namespace {

// Gaz et al. 2019 (docs/robot.md §2): mass, COM, and inertia about the COM in
// link axes, in MJCF's fullinertia order ixx iyy izz ixy ixz iyz.
struct Inertial {
  double m, c[3], i[6];
};
constexpr Inertial kLinks[7] = {
    {4.970684,
     {3.875e-3, 2.081e-3, -0.04762},
     {7.0337e-1, 7.0661e-1, 9.1170e-3, -1.3900e-4, 6.7720e-3, 1.9169e-2}},
    {0.646926,
     {-3.141e-3, -2.872e-2, 3.495e-3},
     {7.9620e-3, 2.8110e-2, 2.5995e-2, -3.9250e-3, 1.0254e-2, 7.0400e-4}},
    {3.228604,
     {2.7518e-2, 3.9252e-2, -6.6502e-2},
     {3.7242e-2, 3.6155e-2, 1.0830e-2, -4.7610e-3, -1.1396e-2, -1.2805e-2}},
    {3.587895,
     {-5.317e-2, 1.04419e-1, 2.7454e-2},
     {2.5853e-2, 1.9552e-2, 2.8323e-2, 7.7960e-3, -1.3320e-3, 8.6410e-3}},
    {1.225946,
     {-1.1953e-2, 4.1065e-2, -3.8437e-2},
     {3.5549e-2, 2.9474e-2, 8.6270e-3, -2.1170e-3, -4.0370e-3, 2.2900e-4}},
    {1.666555,
     {6.0149e-2, -1.4117e-2, -1.0517e-2},
     {1.9640e-3, 4.3540e-3, 5.4330e-3, 1.0900e-4, -1.1580e-3, 3.4100e-4}},
    {0.735522,
     {1.0517e-2, -4.252e-3, 6.1597e-2},
     {1.2516e-2, 1.0027e-2, 4.8150e-3, -4.2800e-4, -1.1960e-3, -7.4100e-4}},
};

}  // namespace

std::string MakeMjcf(const World& world, const MujocoSimConfig& config) {
  const control::PandaLimits limits = control::PandaDefaultLimits();
  std::ostringstream x;
  x.precision(10);
  x << "<mujoco model=\"rtlplan panda (" << world.name() << ")\">\n"
    << "  <compiler angle=\"radian\" autolimits=\"true\"/>\n"
    << "  <option timestep=\"0.001\" integrator=\"Euler\" cone=\"elliptic\" gravity=\"0 0 "
       "-9.81\"/>\n"
    << "  <default><joint armature=\"0.1\" damping=\"0.5\"/>"
    << "<geom contype=\"0\" conaffinity=\"0\" rgba=\"0.85 0.85 0.88 1\"/></default>\n"
    << "  <worldbody>\n"
    << "    <light pos=\"0.5 0 2\" dir=\"0 0 -1\"/>\n"
    << "    <geom name=\"table\" type=\"plane\" size=\"1.5 1.5 0.01\" rgba=\"0.6 0.5 0.4 1\" "
       "contype=\"1\" "
       "conaffinity=\"1\" friction=\"0.3 0.005 0.0001\" solimp=\"0.01 0.95 0.001\"/>\n"
    << "    " << world.MjcfGeoms();
  // The arm: bodies on the DH frames.
  std::string indent = "    ";
  x << indent
    << "<body name=\"link0\"><geom type=\"cylinder\" size=\"0.06 0.07\" pos=\"0 0 0.07\"/>\n";
  for (int k = 0; k < 7; ++k) {
    const auto& dh = control::PandaModel::kDh[static_cast<std::size_t>(k)];
    const Inertial& in = kLinks[k];
    indent += "  ";
    x << indent << "<body name=\"link" << k + 1 << "\" pos=\"" << dh.a << " "
      << -dh.d * std::sin(dh.alpha) << " " << dh.d * std::cos(dh.alpha) << "\" quat=\""
      << std::cos(dh.alpha / 2) << " " << std::sin(dh.alpha / 2) << " 0 0\">\n";
    x << indent << "  <joint name=\"j" << k + 1 << "\" type=\"hinge\" axis=\"0 0 1\" range=\""
      << limits.q_min[k] << " " << limits.q_max[k] << "\"/>\n";
    x << indent << "  <inertial pos=\"" << in.c[0] << " " << in.c[1] << " " << in.c[2]
      << "\" mass=\"" << in.m << "\" fullinertia=\"" << in.i[0] << " " << in.i[1] << " " << in.i[2]
      << " " << in.i[3] << " " << in.i[4] << " " << in.i[5] << "\"/>\n";
    x << indent << "  <geom type=\"capsule\" size=\"0.045\" fromto=\"0 0 -0.05 0 0 0.05\"/>\n";
  }
  // Flange, tool (−45° about z, like the Franka Hand) and the pad; the site at its face.
  const double half = std::min(0.01, config.tool_length / 2);
  x << indent << "  <body name=\"tool\" pos=\"0 0 " << control::PandaModel::kFlangeLength
    << "\" quat=\"" << std::cos(-M_PI / 8) << " 0 0 " << std::sin(-M_PI / 8) << "\">\n"
    << indent
    << "    <inertial pos=\"0 0 0.05\" mass=\"0.35\" diaginertia=\"0.0005 0.0005 0.0003\"/>\n"
    << indent << "    <geom type=\"cylinder\" size=\"0.02 " << (config.tool_length - 2 * half) / 2
    << "\" pos=\"0 0 " << (config.tool_length - 2 * half) / 2 << "\"/>\n"
    << indent << "    <geom name=\"pad\" type=\"box\" size=\"0.04 0.025 " << half << "\" pos=\"0 0 "
    << config.tool_length - half
    << "\" rgba=\"0.2 0.3 0.8 1\" contype=\"1\" conaffinity=\"1\" condim=\"3\" "
       "friction=\"0.3 0.005 0.0001\" solimp=\"0.01 0.95 0.001\"/>\n"
    << indent << "    <site name=\"tcp\" pos=\"0 0 " << config.tool_length
    << "\" size=\"0.005\"/>\n"
    << indent << "  </body>\n";
  for (int k = 7; k >= 0; --k) {
    x << indent << "</body>\n";
    if (indent.size() > 2) indent.resize(indent.size() - 2);
  }
  x << "  </worldbody>\n  <actuator>\n";
  for (int k = 0; k < 7; ++k)
    x << "    <motor joint=\"j" << k + 1 << "\" ctrlrange=\"" << -limits.tau_max[k] << " "
      << limits.tau_max[k] << "\" ctrllimited=\"true\"/>\n";
  x << "  </actuator>\n</mujoco>\n";
  return x.str();
}

}  // namespace rtlplan::sim
