// One motion step: f̂(x), target selection, the QP, mixing (docs/architecture.md §8: <= 3 µs
// median, zero allocations).
#include <cmath>
#include <numbers>

#include "bench_util.h"
#include "rtlplan/motion/motion_planner.h"

namespace rtlplan::bench {
namespace {

ds::FourierCurve Wipe(int harmonics) {
  std::vector<Vec3> pts;
  for (int i = 0; i < 400; ++i) {
    const double phi = 2 * std::numbers::pi * i / 400;
    pts.emplace_back(0.5 + 0.12 * std::cos(phi) + 0.02 * std::cos(3 * phi), 0.1 * std::sin(phi),
                     0.3);
  }
  return ds::FourierCurve::Fit(pts, 8.0, {.harmonics = harmonics, .look_ahead = 1});
}

// Args: harmonics, spheres (besides the board's half-space), capsules (moving, as a
// person's limbs do: updated with their velocity every step).
void BM_MotionStep(benchmark::State& state) {
  const ds::FourierCurve wipe = Wipe(static_cast<int>(state.range(0)));
  motion::MotionConfig c;
  c.half_spaces.push_back({Vec3::UnitZ(), 0.29});
  for (int i = 0; i < static_cast<int>(state.range(1)); ++i) {
    c.spheres.push_back({Vec3(0.62, 0.02 * i, 0.3), 0.02});
  }
  const int capsules = static_cast<int>(state.range(2));
  for (int i = 0; i < capsules; ++i) {
    c.capsules.push_back({Vec3(0.8, -0.3, 0.2 + 0.05 * i), Vec3(0.8, 0.3, 0.2 + 0.05 * i), 0.03});
  }
  motion::MotionPlanner p(c);
  p.SetNominal(&wipe, 0.0);
  Vec3 x = wipe.Position(0.0) + Vec3(0.01, 0, 0.01);
  motion::MotionOutput out;
  std::uint64_t k = 0;
  TimePerCall(
      state,
      [&] {
        const double t = static_cast<double>(k++) * 1e-3;
        if (k % 4000 == 0) p.SetNominal(&wipe, t);  // a switch now and then: mixing
        for (int i = 0; i < capsules; ++i) {
          const double dx = 0.02 * std::sin(t);
          motion::Capsule cap = c.capsules[static_cast<std::size_t>(i)];
          cap.a.x() += dx;
          cap.b.x() += dx;
          p.UpdateCapsule(i, cap, Vec3(0.02 * std::cos(t), 0, 0));
        }
        p.Step(x, t, out);
        x += 1e-3 * out.x_ref_dot;
      },
      3.0);
}

BENCHMARK(BM_MotionStep)->Args({20, 0, 0})->Args({20, 2, 0})->Args({5, 2, 0})->Args({20, 4, 3});

// Full pose: the same loop turning the tool by up to 0.5 rad (orientation harmonics as
// the position's), stepped at a pose: the position QP (8) and the orientation CLF QP.
// Args: harmonics, spheres.
void BM_FullPoseMotionStep(benchmark::State& state) {
  const int harmonics = static_cast<int>(state.range(0));
  std::vector<double> phases;
  std::vector<Vec3> pts;
  std::vector<Quat> quats;
  for (int i = 0; i < 400; ++i) {
    const double phi = 2 * std::numbers::pi * i / 400;
    phases.push_back(phi);
    pts.emplace_back(0.5 + 0.12 * std::cos(phi) + 0.02 * std::cos(3 * phi), 0.1 * std::sin(phi),
                     0.3);
    quats.push_back(Quat(0, 1, 0, 0) *
                    ExpMap(Vec3(0.5 * std::sin(phi), 0.2 * std::cos(2 * phi), 0.1)));
  }
  const ds::FourierCurve::Options o{.harmonics = harmonics, .look_ahead = 1};
  const ds::FourierCurve fit = ds::FourierCurve::FitPhased(phases, pts, 8.0, o);
  const ds::FourierCurve stir(fit.cosine_coefficients(), fit.sine_coefficients(), 8.0, o,
                              ds::FourierCurve::FitOrientation(phases, quats, harmonics, 5.0));
  motion::MotionConfig c;
  c.half_spaces.push_back({Vec3::UnitZ(), 0.29});
  for (int i = 0; i < static_cast<int>(state.range(1)); ++i) {
    c.spheres.push_back({Vec3(0.62, 0.02 * i, 0.3), 0.02});
  }
  motion::MotionPlanner p(c);
  p.SetNominal(&stir, 0.0);
  Vec3 x = stir.Position(0.0) + Vec3(0.01, 0, 0.01);
  Quat q = ExpMap(Vec3(0.1, 0, 0)) * stir.reference().orientation[0];
  motion::MotionOutput out;
  std::uint64_t k = 0;
  TimePerCall(
      state,
      [&] {
        const double t = static_cast<double>(k++) * 1e-3;
        if (k % 4000 == 0) p.SetNominal(&stir, t);  // a switch now and then: mixing
        p.Step(x, q, t, out);
        x += 1e-3 * out.x_ref_dot;
        q = (ExpMap(1e-3 * out.omega_ref) * q).normalized();
      },
      3.0);
}

BENCHMARK(BM_FullPoseMotionStep)->Args({20, 0})->Args({20, 2});

}  // namespace
}  // namespace rtlplan::bench

BENCHMARK_MAIN();
