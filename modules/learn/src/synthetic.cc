#include "rtlplan/learn/synthetic.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

namespace rtlplan::learn {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kBoardZ = 0.02;

double Lift(double phi) {  // 0 in the contact half, a C¹ bump in the return half
  const double s = std::max(0.0, -std::sin(phi));
  return s * s;
}

Vec3 Path(MotionKind kind, double phi) {
  switch (kind) {
    case MotionKind::kWipeLeft:
    case MotionKind::kWipeRight: {
      const double side = kind == MotionKind::kWipeLeft ? -1.0 : 1.0;
      return {0.44 + 0.13 * std::sin(3 * phi), side * (0.28 - 0.18 * std::cos(phi)),
              kBoardZ + 0.15 * Lift(phi)};
    }
    case MotionKind::kWipeStain:  // short strokes over a 6 cm stain, back lifted
      return {0.45 + 0.03 * std::sin(3 * phi), 0.15 - 0.03 * std::cos(phi),
              kBoardZ + 0.06 * Lift(phi)};
    case MotionKind::kLegs: {  // around a cylinder along y: axis (x 0.42, z 0.15), r 7 cm
      const double theta = 0.6 * std::sin(3 * phi), r = 0.07 + 0.06 * Lift(phi);
      return {0.42 + r * std::sin(theta), -0.3 - 0.2 * std::cos(phi), 0.15 + r * std::cos(theta)};
    }
    case MotionKind::kHands: {  // around a cylinder along x: axis (y 0.38, z 0.3), r 3.5 cm
      const double theta = 0.9 * std::sin(4 * phi), r = 0.035 + 0.06 * Lift(phi);
      return {0.4 - 0.12 * std::cos(phi), 0.38 + r * std::sin(theta), 0.3 + r * std::cos(theta)};
    }
    case MotionKind::kBack: {  // strokes along x on z = 0.25 − 1.5 (y − 0.12)², back lifted
      const double y = 0.12 + 0.06 * std::sin(2 * phi);
      return {0.45 - 0.15 * std::cos(phi), y,
              0.25 - 1.5 * (y - 0.12) * (y - 0.12) + 0.08 * Lift(phi)};
    }
  }
  return Vec3::Zero();
}

}  // namespace

std::string_view MotionKindName(MotionKind kind) noexcept {
  switch (kind) {
    case MotionKind::kWipeLeft:
      return "wipe_left";
    case MotionKind::kWipeRight:
      return "wipe_right";
    case MotionKind::kWipeStain:
      return "wipe_stain";
    case MotionKind::kLegs:
      return "legs";
    case MotionKind::kHands:
      return "hands";
    case MotionKind::kBack:
      return "back";
  }
  return "?";
}

std::vector<MotionKind> AllMotionKinds() {
  return {MotionKind::kWipeLeft, MotionKind::kWipeRight, MotionKind::kWipeStain,
          MotionKind::kLegs,     MotionKind::kHands,     MotionKind::kBack};
}

MotionKind ParseMotionKind(std::string_view name) {
  for (const MotionKind k : AllMotionKinds()) {
    if (MotionKindName(k) == name) return k;
  }
  throw std::invalid_argument("unknown motion '" + std::string(name) +
                              "' (known: wipe_left, wipe_right, wipe_stain, legs, hands, back)");
}

double NominalDuration(MotionKind kind) noexcept {
  switch (kind) {
    case MotionKind::kWipeLeft:
      return 14.7;
    case MotionKind::kWipeRight:
      return 11.6;
    case MotionKind::kWipeStain:
      return 6.0;
    case MotionKind::kLegs:
      return 7.3;
    case MotionKind::kHands:
      return 13.4;
    case MotionKind::kBack:
      return 5.4;
  }
  return 10.0;
}

Vec3 NominalPath(MotionKind kind, double s) noexcept { return Path(kind, 2 * kPi * s); }

std::vector<ds::Demonstration> GenerateDemonstrations(MotionKind kind, int count,
                                                      std::uint64_t seed, int samples) {
  if (count < 1 || samples < 2)
    throw std::invalid_argument("GenerateDemonstrations: count >= 1, samples >= 2");
  std::mt19937_64 rng(seed ^ (0x9e3779b97f4a7c15ULL * (static_cast<std::uint64_t>(kind) + 1)));
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  // The centroid of the path, for scaling about it.
  Vec3 centre = Vec3::Zero();
  for (int i = 0; i < 64; ++i) centre += NominalPath(kind, i / 64.0) / 64.0;
  std::vector<ds::Demonstration> demos;
  for (int d = 0; d < count; ++d) {
    ds::Demonstration demo;
    demo.source = std::string(MotionKindName(kind)) + "#" + std::to_string(d);
    demo.duration = NominalDuration(kind) * std::clamp(1.0 + 0.05 * normal(rng), 0.85, 1.15);
    // Timing warp φ(s) = 2πs + Σ ε_k (sin(2πks + p_k) − sin p_k): φ(0) = 0, φ(1) = 2π,
    // monotone since ε_1 + 2ε_2 < 1. Kept small (≤ 0.01 rad): a
    // larger warp would make a time-aligned RMSE measure the demonstrator, not the model.
    const double e1 = 0.002 + 0.004 * uniform(rng), e2 = 0.003 * uniform(rng);
    const double p1 = 2 * kPi * uniform(rng), p2 = 2 * kPi * uniform(rng);
    const Vec3 offset(0.001 * normal(rng), 0.001 * normal(rng), 0.0);
    const double scale = 1.0 + 0.005 * normal(rng);
    double freq[3][3], amp[3][3], phase[3][3];
    for (int a = 0; a < 3; ++a) {
      for (int k = 0; k < 3; ++k) {
        freq[a][k] = 7.0 + 5.0 * uniform(rng);
        amp[a][k] = 0.0004 / std::sqrt(3.0) * (0.5 + uniform(rng));
        phase[a][k] = 2 * kPi * uniform(rng);
      }
    }
    for (int i = 0; i < samples; ++i) {
      // Sample-time jitter (±3 ms of a recorder's clock), except at the ends of the period.
      const double jitter = i == 0 || i == samples - 1 ? 0.0 : 0.003 * (2 * uniform(rng) - 1);
      const double s = static_cast<double>(i) / (samples - 1) + jitter / demo.duration;
      const double phi = 2 * kPi * s + e1 * (std::sin(2 * kPi * s + p1) - std::sin(p1)) +
                         e2 * (std::sin(4 * kPi * s + p2) - std::sin(p2));
      Vec3 p = Path(kind, phi);
      // Scale and shift in the horizontal plane, so surfaces keep their height.
      p.head<2>() = centre.head<2>() + scale * (p.head<2>() - centre.head<2>()) + offset.head<2>();
      const double t = s * demo.duration;
      for (int a = 0; a < 3; ++a) {
        double tremor = 0.00015 * normal(rng);
        for (int k = 0; k < 3; ++k)
          tremor += amp[a][k] * std::sin(2 * kPi * freq[a][k] * t + phase[a][k]);
        p[a] += tremor;
      }
      demo.position.push_back(p);
      demo.orientation.emplace_back(0.0, 1.0, 0.0, 0.0);  // tool pointing down (w, x, y, z)
    }
    demos.push_back(std::move(demo));
  }
  return demos;
}

}  // namespace rtlplan::learn
