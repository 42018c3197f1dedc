// The libtorch Neural-ODE trainer (built only when libtorch is found).
#include <dlfcn.h>
#include <torch/torch.h>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <chrono>
#include <cmath>

#include "rtlplan/learn/node_trainer.h"

namespace rtlplan::learn {

namespace {

// One thread for OpenBLAS too, whichever BLAS libtorch picked up: through dlsym, so
// that no BLAS is linked by us (docs/learning.md §2: 2 threads on 2 cores made
// an iteration 12× slower).
void SingleThreaded() {
  torch::set_num_threads(1);
  for (const char* name : {"openblas_set_num_threads", "goto_set_num_threads"}) {
    if (void* f = dlsym(RTLD_DEFAULT, name)) reinterpret_cast<void (*)(int)>(f)(1);
  }
}

// The heap kept while training, trimmed after. glibc gives the top of its heap back to
// the OS whenever 128 KB of it is free, and every iteration frees and takes back the
// autograd graph's tensors (tens of MB): measured, page faults made the recipe 1.7×
// slower (600 iterations, one core: 34.6 s against 20.1 s kept, the same peak memory
// and the same weights). Process-wide, like the thread count; after training the
// thresholds are glibc's defaults again, fixed (no longer adapted to the allocations).
class HeapKept {
 public:
  HeapKept() {
#if defined(__GLIBC__)
    mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's largest
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
#endif
  }
  ~HeapKept() {
#if defined(__GLIBC__)
    mallopt(M_TRIM_THRESHOLD, 128 << 10);
    mallopt(M_MMAP_THRESHOLD, 128 << 10);
    malloc_trim(0);
#endif
  }
  HeapKept(const HeapKept&) = delete;
  HeapKept& operator=(const HeapKept&) = delete;
};

struct FieldNetImpl : torch::nn::Module {
  FieldNetImpl(int width, int hidden_layers) {
    int in = 3;
    for (int k = 0; k <= hidden_layers; ++k) {
      const int out = k == hidden_layers ? 3 : width;
      auto layer = register_module("l" + std::to_string(k),
                                   torch::nn::Linear(torch::nn::LinearOptions(in, out)));
      torch::nn::init::orthogonal_(layer->weight);
      layers.push_back(layer);
      in = out;
    }
  }
  torch::Tensor forward(torch::Tensor z) {
    for (std::size_t k = 0; k < layers.size(); ++k) {
      z = layers[k]->forward(z);
      if (k + 1 < layers.size()) z = torch::tanh(z);
    }
    return z;
  }
  std::vector<torch::nn::Linear> layers;
};
TORCH_MODULE(FieldNet);

// The exported MLP: normalisation folded into the first and last layers.
ds::Mlp Export(FieldNet& net, const torch::Tensor& mu, const torch::Tensor& s_in,
               const torch::Tensor& s_out) {
  torch::NoGradGuard no_grad;
  std::vector<ds::Mlp::Layer> layers;
  const std::size_t last = net->layers.size() - 1;
  for (std::size_t k = 0; k < net->layers.size(); ++k) {
    torch::Tensor w = net->layers[k]->weight.detach().clone();
    torch::Tensor b = net->layers[k]->bias.detach().clone();
    if (k == 0) {  // g((x − μ)/s): W' = W diag(1/s), b' = b − W (μ/s)
      b = b - torch::matmul(w, mu / s_in);
      w = w / s_in.unsqueeze(0);
    }
    if (k == last) {  // s_out ⊙ (W h + b)
      w = w * s_out.unsqueeze(1);
      b = b * s_out;
    }
    w = w.contiguous().to(torch::kFloat32);
    b = b.contiguous().to(torch::kFloat32);
    ds::Mlp::Layer l;
    l.weight.resize(w.size(0), w.size(1));
    l.bias.resize(b.size(0));
    const float* wp = w.data_ptr<float>();
    const float* bp = b.data_ptr<float>();
    for (int r = 0; r < w.size(0); ++r) {
      for (int c = 0; c < w.size(1); ++c) l.weight(r, c) = wp[r * w.size(1) + c];
      l.bias[r] = bp[r];
    }
    layers.push_back(std::move(l));
  }
  return ds::Mlp(std::move(layers));
}

// The field c·mlp: the last layer scaled (a motion c times as fast).
ds::Mlp TimeScaled(const ds::Mlp& mlp, double c) {
  std::vector<ds::Mlp::Layer> layers = mlp.layers();
  layers.back().weight *= static_cast<float>(c);
  layers.back().bias *= static_cast<float>(c);
  return ds::Mlp(std::move(layers));
}

// Mean over the demos of the one-period rollout RMSE of c·mlp, m.
double ScaledRmse(const ds::Mlp& mlp, double c, const std::vector<ds::Demonstration>& demos) {
  const ds::Mlp scaled = TimeScaled(mlp, c);
  double rmse = 0;
  for (const auto& d : demos) rmse += RolloutRmse(scaled, d) / static_cast<double>(demos.size());
  return rmse;
}

// The time scale c ∈ [low, high] with the least ScaledRmse: a grid of 21 (c = 1 among them
// when it lies within), then a golden-section search around the grid's best to 1e-4 of
// the range. About 35 rollouts. Returns the RMSE; `c` gets the scale.
double FitTimeScale(const ds::Mlp& mlp, const std::vector<ds::Demonstration>& demos, double low,
                    double high, double& c) {
  const double step = (high - low) / 20;
  c = low;
  double best = 1e300;
  for (int j = 0; j <= 20; ++j) {
    const double cj = low + step * j;
    const double e = ScaledRmse(mlp, cj, demos);
    if (e < best) {
      best = e;
      c = cj;
    }
  }
  if (low <= 1.0 && 1.0 <= high) {
    const double e = ScaledRmse(mlp, 1.0, demos);
    if (e < best) {
      best = e;
      c = 1.0;
    }
  }
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  double lo = std::max(low, c - step), hi = std::min(high, c + step);
  double a = hi - g * (hi - lo), b = lo + g * (hi - lo);
  double fa = ScaledRmse(mlp, a, demos), fb = ScaledRmse(mlp, b, demos);
  while (hi - lo > 1e-4 * (high - low)) {
    if (fa < fb) {
      hi = b;
      b = a;
      fb = fa;
      a = hi - g * (hi - lo);
      fa = ScaledRmse(mlp, a, demos);
    } else {
      lo = a;
      a = b;
      fa = fb;
      b = lo + g * (hi - lo);
      fb = ScaledRmse(mlp, b, demos);
    }
  }
  if (std::min(fa, fb) < best) {
    best = std::min(fa, fb);
    c = fa < fb ? a : b;
  }
  return best;
}

// The closed curve through one demo's period: its trigonometric interpolant (the m
// samples of a period, the last sample, equal to the first, dropped), exact for a
// band-limited curve such as the Fourier curve Learn teaches from (at most 200
// harmonics); of more samples, the first kMaxHarmonics harmonics. Positions and their
// derivatives in normalised time at any phases, as tensors.
struct ClosedCurve {
  static constexpr int kMaxHarmonics = 256;
  torch::Tensor freq;      // [K], 2πk
  torch::Tensor cos_part;  // [K, 3]
  torch::Tensor sin_part;  // [K, 3]

  ClosedCurve(const ds::Demonstration& d, int m) {
    const int k_max = std::min(m / 2, kMaxHarmonics);
    freq = torch::empty({k_max + 1}, torch::kFloat64);
    cos_part = torch::zeros({k_max + 1, 3}, torch::kFloat64);
    sin_part = torch::zeros({k_max + 1, 3}, torch::kFloat64);
    auto f = freq.accessor<double, 1>();
    auto a = cos_part.accessor<double, 2>();
    auto b = sin_part.accessor<double, 2>();
    for (int k = 0; k <= k_max; ++k) {
      f[k] = 2 * M_PI * k;
      // The Nyquist term of an even m is shared by ±m/2: half of it each way.
      const double w = (k == 0 || (2 * k == m)) ? 1.0 / m : 2.0 / m;
      for (int i = 0; i < m; ++i) {
        const double angle = 2 * M_PI * k * i / m;
        for (int c = 0; c < 3; ++c) {
          a[k][c] += w * demo_at(d, i, c) * std::cos(angle);
          if (2 * k != m) b[k][c] += w * demo_at(d, i, c) * std::sin(angle);
        }
      }
    }
  }
  static double demo_at(const ds::Demonstration& d, int i, int c) {
    return d.position[static_cast<std::size_t>(i)][c];
  }
  // Positions and velocities (d/ds) at phases s ∈ [0, 1), float32.
  std::pair<torch::Tensor, torch::Tensor> At(const torch::Tensor& s) const {
    const torch::Tensor angle = s.to(torch::kFloat64).unsqueeze(1) * freq.unsqueeze(0);
    const torch::Tensor c = torch::cos(angle), sn = torch::sin(angle);
    const torch::Tensor x = torch::matmul(c, cos_part) + torch::matmul(sn, sin_part);
    const torch::Tensor v = torch::matmul(c, sin_part * freq.unsqueeze(1)) -
                            torch::matmul(sn, cos_part * freq.unsqueeze(1));
    return {x.to(torch::kFloat32), v.to(torch::kFloat32)};
  }
};

// Iteration `it` of `n` on a cosine from `peak` down to `floor`·peak: peak·(floor +
// half·(1 + cos(π it/(n − 1)))), half = (1 − floor)/2 written out.
double CosineRate(double peak, double floor, double half, int it, int n) {
  return peak * (floor + half * (1 + std::cos(M_PI * it / std::max(1, n - 1))));
}

void SetRate(torch::optim::Adam& optimiser, double lr) {
  for (auto& group : optimiser.param_groups())
    static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
}

}  // namespace

bool NodeTrainerAvailable() noexcept { return true; }

namespace {

Result<NodeTrainResult> Train(const std::vector<ds::Demonstration>& demos,
                              const NodeTrainOptions& options,
                              const std::function<void(const NodeProgress&)>& progress) {
  auto fail = [](const std::string& message) {
    Diagnostic d;
    d.source = "rtlplan learn";
    d.message = message;
    return Result<NodeTrainResult>::Failure({d});
  };
  if (demos.empty()) return fail("no demonstrations");
  if ((options.phases.empty() && options.field_iterations < 1) || options.batch < 1 ||
      options.field_batch < 1 || options.width < 1 || options.hidden_layers < 1)
    return fail("bad training options (iterations, batches, width and layers must be positive)");
  if (options.check_every < 1) return fail("bad training options (check_every must be positive)");
  const int m = static_cast<int>(demos[0].position.size()) - 1;  // samples of one period
  for (const auto& d : demos) {
    if (static_cast<int>(d.position.size()) - 1 != m || m < 8)
      return fail("every demonstration must have the same number of samples (>= 9); resample them");
  }
  const std::vector<ds::Demonstration>& judged = options.judged.empty() ? demos : options.judged;
  if (judged.size() != demos.size())
    return fail("the demos to judge the checkpoints against must be one per training demo");
  for (std::size_t d = 0; d < demos.size(); ++d) {
    if (judged[d].position.size() != demos[d].position.size())
      return fail(
          "each demo to judge the checkpoints against must have its training demo's samples");
  }
  SingleThreaded();
  const HeapKept heap;
  torch::manual_seed(options.seed);
  const auto start_time = std::chrono::steady_clock::now();
  auto seconds = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  };
  // Data: the points of every demo's period, their tangents, and their ids.
  const int count = static_cast<int>(demos.size()) * m;
  torch::Tensor points = torch::empty({count, 3}, torch::kFloat32);
  {
    auto a = points.accessor<float, 2>();
    for (std::size_t d = 0; d < demos.size(); ++d) {
      for (int i = 0; i < m; ++i) {
        for (int c = 0; c < 3; ++c)
          a[static_cast<int>(d) * m + i][c] =
              static_cast<float>(demos[d].position[static_cast<std::size_t>(i)][c]);
      }
    }
  }
  const double h = 1.0 / m;
  // Index of sample (i + k) mod m of the same demo, for every global index and k.
  auto shifted = [&](const torch::Tensor& idx, int k) {
    torch::Tensor demo = torch::div(idx, m, "floor");
    return demo * m + torch::remainder(idx - demo * m + k, m);
  };
  const torch::Tensor all = torch::arange(count, torch::kLong);
  const torch::Tensor next = points.index_select(0, shifted(all, 1));
  const torch::Tensor prev = points.index_select(0, shifted(all, -1));
  torch::Tensor tangents = next - prev;
  tangents = tangents / tangents.norm(2, 1, true).clamp_min(1e-9);
  const torch::Tensor velocity = (next - points) / h;
  const torch::Tensor mu = points.mean(0);
  const torch::Tensor s_in = points.std(0).clamp_min(1e-3);
  const torch::Tensor s_out = velocity.std(0).clamp_min(1e-3);

  FieldNet net(options.width, options.hidden_layers);
  auto field = [&](const torch::Tensor& x) { return s_out * net->forward((x - mu) / s_in); };
  auto rk4 = [&](const torch::Tensor& x) {
    const torch::Tensor k1 = field(x);
    const torch::Tensor k2 = field(x + 0.5 * h * k1);
    const torch::Tensor k3 = field(x + 0.5 * h * k2);
    const torch::Tensor k4 = field(x + h * k3);
    return x + (h / 6.0) * (k1 + 2 * k2 + 2 * k3 + k4);
  };
  torch::optim::Adam optimiser(
      net->parameters(),
      torch::optim::AdamOptions(options.phases.empty() ? 1e-3 : options.phases[0].learning_rate));
  int total = 0;
  for (const NodePhase& p : options.phases) total += p.iterations;
  total += std::max(0, options.field_iterations);
  std::optional<ds::Mlp> best;
  double best_rmse = 1e300;
  bool best_round = false;
  int best_iteration = 0, iteration = 0;
  double best_scale = 1.0;
  double first_loss = 0, last_loss = 0;
  int first_n = 0;
  std::vector<double> recent;
  int steps = 0;  // optimiser steps taken
  // One step of `opt` down `loss`, the gradient clipped; the loss's value.
  auto descend = [&](torch::optim::Optimizer& opt, const torch::Tensor& loss) {
    opt.zero_grad();
    loss.backward();
    torch::nn::utils::clip_grad_norm_(net->parameters(), options.gradient_clip);
    opt.step();
    ++steps;
    return loss.item<double>();
  };
  int checked_at = -1;  // steps at the last checkpoint (the same weights are judged once)
  auto checkpoint = [&] {
    if (checked_at == steps) return;
    checked_at = steps;
    const ds::Mlp candidate = Export(net, mu, s_in, s_out);
    // The time scale: the one with the least RMSE among those that keep the cycle's period
    // within period_tolerance of the demos' (a field c times as fast runs its cycle in 1/c
    // of the time); without a period found, the least RMSE's within [0.95, 1.05].
    double c = 1.0, rmse = 0;
    const double period =
        options.period_tolerance > 0 ? RolloutPeriod(candidate, judged.front()) : 0.0;
    if (period > 0.8 && period < 1.25) {
      rmse = FitTimeScale(candidate, judged, period / (1 + options.period_tolerance),
                          period / (1 - options.period_tolerance), c);
    } else {
      rmse = FitTimeScale(candidate, judged, 0.95, 1.05, c);
    }
    // A checkpoint whose cycle comes round in about the demos' period beats one whose
    // rollout stalls (at a slow stretch, where a small error is a rest point) or runs
    // round twice, however close its first period.
    const bool round = period > 0.8 && period < 1.25;
    if (!best || (round && !best_round) || (round == best_round && rmse < best_rmse)) {
      best_round = round;
      best_rmse = rmse;
      best_iteration = iteration;
      best_scale = c;
      best = TimeScaled(candidate, c);
    }
  };
  // Phase 0, the field regressed onto the demos' closed curves (derivative matching): at
  // points of the curve, and pushed off it normally by δ within a tube that keeps clear
  // of the curve's other branches and inside its bends, f(x) = dc/ds − λδ (the pushes'
  // decay). Each error is weighed relative to the speed there: a field of position alone
  // sets its phase by its speed, so where the demo is slow an error of the same size lags
  // it more. No rollouts: thousands of cheap steps put the field near its cycle, which
  // the shooting windows then refine.
  bool out_of_time = false;
  if (options.field_iterations > 0) {
    std::vector<ClosedCurve> curves;
    std::vector<torch::Tensor> tubes;
    double mean_speed = 0;
    for (std::size_t d = 0; d < demos.size(); ++d) {
      // The set-up is m² a demo: a stop asked for meanwhile is heard between demos.
      if (options.stop && options.stop()) return fail("stopped before training began");
      curves.emplace_back(demos[d], m);
      const torch::Tensor s = torch::arange(m, torch::kFloat64) / m;
      const auto [x, v] = curves.back().At(s);
      auto xa = x.accessor<float, 2>();
      auto va = v.accessor<float, 2>();
      std::vector<double> arc(static_cast<std::size_t>(m) + 1, 0.0);
      for (int i = 0; i < m; ++i) {
        double step = 0;
        for (int c = 0; c < 3; ++c) step += std::pow(xa[(i + 1) % m][c] - xa[i][c], 2);
        arc[static_cast<std::size_t>(i) + 1] = arc[static_cast<std::size_t>(i)] + std::sqrt(step);
      }
      const double length = arc.back();
      torch::Tensor tube = torch::empty({m}, torch::kFloat32);
      auto ta = tube.accessor<float, 1>();
      for (int i = 0; i < m; ++i) {
        double speed = 0;
        for (int c = 0; c < 3; ++c) speed += double(va[i][c]) * va[i][c];
        mean_speed += std::sqrt(speed) / (m * static_cast<double>(demos.size()));
        double clear = options.push_sigma * 4;
        for (int j = 0; j < m; ++j) {
          double dist = 0;
          for (int c = 0; c < 3; ++c) dist += std::pow(xa[j][c] - xa[i][c], 2);
          dist = std::sqrt(dist);
          const double along =
              std::abs(arc[static_cast<std::size_t>(i)] - arc[static_cast<std::size_t>(j)]);
          const double apart = std::min(along, length - along);
          if (apart > 2 * dist + 1e-6) clear = std::min(clear, dist);
        }
        // Inside a bend: the radius through the samples either side.
        const int a = (i + m - 1) % m, b = (i + 1) % m;
        double ab = 0, ai = 0, ib = 0;
        for (int c = 0; c < 3; ++c) {
          ab += std::pow(xa[b][c] - xa[a][c], 2);
          ai += std::pow(xa[i][c] - xa[a][c], 2);
          ib += std::pow(xa[b][c] - xa[i][c], 2);
        }
        double cross = 0;
        {
          const double u0 = xa[i][0] - xa[a][0], u1 = xa[i][1] - xa[a][1], u2 = xa[i][2] - xa[a][2];
          const double w0 = xa[b][0] - xa[a][0], w1 = xa[b][1] - xa[a][1], w2 = xa[b][2] - xa[a][2];
          cross = std::sqrt(std::pow(u1 * w2 - u2 * w1, 2) + std::pow(u2 * w0 - u0 * w2, 2) +
                            std::pow(u0 * w1 - u1 * w0, 2));
        }
        const double radius =
            cross > 1e-12 ? std::sqrt(ab * ai * ib) / (2 * cross) : options.push_sigma * 4;
        ta[i] = static_cast<float>(std::min({options.push_sigma, clear / 4, radius / 2}));
      }
      tubes.push_back(tube);
    }
    if (!(mean_speed > 1e-9))
      return fail("the demonstrations do not move: there is no motion to learn");
    torch::optim::Adam field_optimiser(net->parameters(),
                                       torch::optim::AdamOptions(options.field_learning_rate));
    const double floor2 = std::pow(0.1 * mean_speed, 2);
    const int per_demo = std::max(2, options.field_batch / static_cast<int>(demos.size()));
    for (int it = 0; it < options.field_iterations && !out_of_time; ++it, ++iteration) {
      // Cosine decay from lr to 0.01 lr over the phase.
      SetRate(field_optimiser,
              CosineRate(options.field_learning_rate, 0.01, 0.495, it, options.field_iterations));
      std::vector<torch::Tensor> xs, targets, weights;
      for (std::size_t d = 0; d < curves.size(); ++d) {
        const torch::Tensor s = torch::rand({per_demo}, torch::kFloat64);
        const auto [x, v] = curves[d].At(s);
        const torch::Tensor speed2 = (v * v).sum(1, true);
        const torch::Tensor t = v / speed2.sqrt().clamp_min(1e-9);
        const torch::Tensor index = (s * m).floor().to(torch::kLong).clamp(0, m - 1);
        const torch::Tensor sigma = tubes[d].index_select(0, index).unsqueeze(1);
        torch::Tensor push = torch::randn({per_demo, 3}) * sigma;
        push = push - (push * t).sum(1, true) * t;
        // Half the points on the curve itself.
        push.slice(0, 0, per_demo / 2).zero_();
        xs.push_back(x + push);
        targets.push_back(v - options.push_decay * push);
        weights.push_back(1.0 / (speed2 + floor2));
      }
      const torch::Tensor x = torch::cat(xs), target = torch::cat(targets), w = torch::cat(weights);
      const torch::Tensor loss = (w * (field(x) - target).pow(2)).sum(1).mean();
      const double value = descend(field_optimiser, loss);
      if (!std::isfinite(value))
        return fail("training diverged (loss is not finite) at iteration " +
                    std::to_string(iteration));
      if ((iteration + 1) % options.check_every == 0 && it + 1 >= options.field_iterations / 2)
        checkpoint();
      if (progress) progress({iteration + 1, total, value, best ? best_rmse : 0.0, seconds()});
      if (options.max_seconds > 0 && seconds() > options.max_seconds) out_of_time = true;
      if (options.stop && options.stop()) out_of_time = true;
    }
    checkpoint();
  }
  for (const NodePhase& phase : options.phases) {
    for (int it = 0; it < phase.iterations && !out_of_time; ++it, ++iteration) {
      // Cosine decay from lr to 0.1 lr over the phase.
      SetRate(optimiser, CosineRate(phase.learning_rate, 0.1, 0.45, it, phase.iterations));
      // A minibatch of starts, clean and pushed off the path.
      const int b = std::min(options.batch, count);
      const torch::Tensor starts = torch::randint(count, {b}, torch::kLong);
      const torch::Tensor x0 = points.index_select(0, starts);
      const torch::Tensor t0 = tangents.index_select(0, starts);
      torch::Tensor push = options.push_sigma * torch::randn({b, 3});
      push = push - (push * t0).sum(1, true) * t0;
      torch::Tensor x = torch::cat({x0, x0 + push});
      torch::Tensor loss = torch::zeros({}, torch::kFloat32);
      for (int k = 1; k <= phase.window; ++k) {
        x = rk4(x);
        const torch::Tensor target = points.index_select(0, shifted(starts, k));
        const torch::Tensor pushed_target = target + std::exp(-options.push_decay * k * h) * push;
        loss = loss + (x - torch::cat({target, pushed_target})).pow(2).mean();
      }
      loss = loss / phase.window;
      const double value = descend(optimiser, loss);
      if (!std::isfinite(value))
        return fail("training diverged (loss is not finite) at iteration " +
                    std::to_string(iteration));
      if (first_n < 25) {
        first_loss += value / 25;
        ++first_n;
      }
      recent.push_back(value);
      if (recent.size() > 25) recent.erase(recent.begin());
      if ((iteration + 1) % options.check_every == 0) checkpoint();
      if (progress) progress({iteration + 1, total, value, best ? best_rmse : 0.0, seconds()});
      if (options.max_seconds > 0 && seconds() > options.max_seconds) out_of_time = true;
      if (options.stop && options.stop()) out_of_time = true;
    }
  }
  checkpoint();
  for (const double v : recent) last_loss += v / static_cast<double>(recent.size());
  if (first_n > 0 && first_n < 25) first_loss *= 25.0 / first_n;
  NodeTrainResult result{std::move(*best), best_rmse, best_iteration, best_scale,
                         iteration,        seconds(), first_loss,     last_loss};
  return result;
}

}  // namespace

Result<NodeTrainResult> TrainNode(const std::vector<ds::Demonstration>& demos,
                                  const NodeTrainOptions& options,
                                  const std::function<void(const NodeProgress&)>& progress) {
  try {
    return Train(demos, options, progress);
  } catch (const std::exception& e) {  // libtorch reports its errors as exceptions
    Diagnostic d;
    d.source = "rtlplan learn";
    std::string what = e.what();
    d.message = "training failed: " + what.substr(0, what.find('\n'));
    return Result<NodeTrainResult>::Failure({d});
  }
}

}  // namespace rtlplan::learn
