// The learned field in the 1 kHz loop: one MLP evaluation (issue budget <= 1 µs
// median, no allocation), for the authors' 3-64-64-64-3 network (fixed-size code)
// and a 3-32-32-3 one (general code), and a whole motion step with a learned field.
#include <random>

#include "bench_util.h"
#include "rtlplan/ds/motion_model.h"
#include "rtlplan/motion/motion_planner.h"

namespace rtlplan::bench {
namespace {

ds::Mlp RandomMlp(std::vector<int> sizes) {
  std::mt19937_64 rng(1);
  std::normal_distribution<float> n(0.0f, 1.0f);
  std::vector<ds::Mlp::Layer> layers;
  for (std::size_t k = 0; k + 1 < sizes.size(); ++k) {
    ds::Mlp::Layer l;
    l.weight.resize(sizes[k + 1], sizes[k]);
    l.bias.resize(sizes[k + 1]);
    for (int r = 0; r < sizes[k + 1]; ++r) {
      for (int c = 0; c < sizes[k]; ++c)
        l.weight(r, c) = n(rng) / std::sqrt(static_cast<float>(sizes[k]));
      l.bias[r] = 0.1f * n(rng);
    }
    layers.push_back(std::move(l));
  }
  return ds::Mlp(std::move(layers));
}

void BM_MlpEvaluate(benchmark::State& state, std::vector<int> sizes) {
  const ds::Mlp mlp = RandomMlp(sizes);
  Vec3 x(0.45, -0.2, 0.05), acc = Vec3::Zero();
  std::uint64_t k = 0;
  TimePerCall(
      state,
      [&] {
        x.x() = 0.45 + 1e-5 * static_cast<double>(k++ % 1000);
        acc += mlp.Evaluate3(x);
        benchmark::DoNotOptimize(acc);
      },
      1.0);
  state.counters["specialised"] = mlp.specialised();
}
BENCHMARK_CAPTURE(BM_MlpEvaluate, authors_3_64_64_64_3, std::vector<int>{3, 64, 64, 64, 3});
BENCHMARK_CAPTURE(BM_MlpEvaluate, small_3_32_32_3, std::vector<int>{3, 32, 32, 3});

// The full-pose network of the authors' cooking models: [p, q] → [v, ω].
void BM_MlpEvaluatePose(benchmark::State& state) {
  const ds::Mlp mlp = RandomMlp({7, 64, 64, 64, 6});
  float x[7] = {0.45f, -0.2f, 0.05f, 0.1f, 0.99f, 0.05f, 0.0f}, y[6];
  float acc = 0;
  std::uint64_t k = 0;
  TimePerCall(
      state,
      [&] {
        x[0] = 0.45f + 1e-5f * static_cast<float>(k++ % 1000);
        mlp.Evaluate(x, y);
        acc += y[0] + y[5];
        benchmark::DoNotOptimize(acc);
      },
      1.0);
  state.counters["specialised"] = mlp.specialised();
}
BENCHMARK(BM_MlpEvaluatePose);

// f̂(x) from the MLP, target selection on its 200-sample reference, QP (8), mixing.
void BM_LearnedMotionStep(benchmark::State& state) {
  const ds::LearnedMotion wipe(RandomMlp({3, 64, 64, 64, 3}), 14.7, Vec3(0.45, -0.2, 0.05), {});
  motion::MotionConfig c;
  c.half_spaces.push_back({Vec3::UnitZ(), 0.0});
  motion::MotionPlanner p(c);
  p.SetNominal(&wipe, 0.0);
  Vec3 x = wipe.reference().position[0] + Vec3(0.01, 0, 0.01);
  motion::MotionOutput out;
  std::uint64_t k = 0;
  TimePerCall(
      state,
      [&] {
        p.Step(x, static_cast<double>(k++) * 1e-3, out);
        x += 1e-3 * out.x_ref_dot;
      },
      3.0);
}
BENCHMARK(BM_LearnedMotionStep);

// The same with a full-pose network: (v, ω) from the 7 → 6 MLP at the pose (the quaternion
// taken in the hemisphere of the reference's nearest sample), both QPs.
void BM_LearnedPoseMotionStep(benchmark::State& state) {
  const ds::LearnedMotion stir(RandomMlp({7, 64, 64, 64, 6}), 2.8, Vec3(0.5, -0.3, 0.2),
                               Quat(0.3, 0.9, 0.1, 0.3).normalized(), {});
  motion::MotionConfig c;
  c.half_spaces.push_back({Vec3::UnitZ(), 0.0});
  motion::MotionPlanner p(c);
  p.SetNominal(&stir, 0.0);
  Vec3 x = stir.reference().position[0] + Vec3(0.01, 0, 0.01);
  Quat q = stir.reference().orientation[0];
  motion::MotionOutput out;
  std::uint64_t k = 0;
  TimePerCall(
      state,
      [&] {
        p.Step(x, q, static_cast<double>(k++) * 1e-3, out);
        x += 1e-3 * out.x_ref_dot;
        q = (ExpMap(1e-3 * out.omega_ref) * q).normalized();
      },
      3.0);
}
BENCHMARK(BM_LearnedPoseMotionStep);

}  // namespace
}  // namespace rtlplan::bench

BENCHMARK_MAIN();
