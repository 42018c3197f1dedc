#include "rtlplan/learn/synthetic.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

#include "rtlplan/core/error.h"

namespace rtlplan::learn {

namespace {

constexpr double kPi = std::numbers::pi;

double Lift(double phi) {  // 0 in the contact half, a C¹ bump in the return half
  const double s = std::max(0.0, -std::sin(phi));
  return s * s;
}

Vec3 StrokesPoint(const StrokesShape& g, double phi) {
  Vec3 p = g.center + std::sin(g.count * phi) * g.stroke - std::cos(phi) * g.travel;
  // The return is lifted, and the height follows the surface's curvature.
  const double dx = p.x() - g.center.x(), dy = p.y() - g.center.y();
  p.z() += g.lift * Lift(phi) + g.curvature_x * dx * dx + g.curvature_y * dy * dy;
  return p;
}

Vec3 WrapPoint(const WrapShape& g, double phi) {
  const double theta = g.sweep * std::sin(g.count * phi);
  const double r = g.radius + g.lift * Lift(phi);
  return g.center - std::cos(phi) * g.travel +
         r * (std::sin(theta) * g.side + std::cos(theta) * g.up);
}

std::uint64_t SplitMix64(std::uint64_t x) noexcept {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// Uniform and normal numbers from the 64-bit Mersenne Twister by fixed formulas,
// so that a seed gives the same draws with every standard library.
class Draws {
 public:
  explicit Draws(std::uint64_t seed) : rng_(seed) {}
  // In [0, 1), with 53 random bits.
  double Uniform() { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }
  // Standard normal, by Box–Muller (one of the pair; u1 in (0, 1] keeps the log finite).
  double Normal() {
    const double u1 = 1.0 - Uniform(), u2 = Uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2 * kPi * u2);
  }

 private:
  std::mt19937_64 rng_;
};

bool Finite(const Vec3& v) { return v.allFinite(); }
bool Unit(const Vec3& v) { return std::abs(v.norm() - 1.0) < 1e-9; }
// Perpendicular within 2e-6 of a right angle's cosine (b may be zero): looser than
// the loader's 1e-6, so that rounding never refuses a pattern it accepted.
bool Perpendicular(const Vec3& a, const Vec3& b) {
  return std::abs(a.dot(b)) <= 2e-6 * a.norm() * b.norm();
}

// The bounds of synthetic.h, as setup checks.
void CheckPattern(const MotionPattern& m) {
  RTLPLAN_THROW_UNLESS(m.duration > 0 && m.duration <= kMaxPatternDuration, m.name, m.duration);
  if (const auto* g = std::get_if<StrokesShape>(&m.shape)) {
    RTLPLAN_THROW_UNLESS(g->count >= 1 && g->count <= kMaxPatternCount, m.name, g->count);
    RTLPLAN_THROW_UNLESS(Finite(g->center) && Finite(g->stroke) && Finite(g->travel) &&
                             std::isfinite(g->curvature_x) && std::isfinite(g->curvature_y),
                         m.name);
    RTLPLAN_THROW_UNLESS(g->lift >= 0 && std::isfinite(g->lift), m.name, g->lift);
  } else {
    const WrapShape& w = std::get<WrapShape>(m.shape);
    RTLPLAN_THROW_UNLESS(w.count >= 1 && w.count <= kMaxPatternCount, m.name, w.count);
    RTLPLAN_THROW_UNLESS(Finite(w.center) && Finite(w.travel), m.name);
    RTLPLAN_THROW_UNLESS(w.radius > 0 && std::isfinite(w.radius), m.name, w.radius);
    RTLPLAN_THROW_UNLESS(w.sweep >= 0 && w.sweep <= kPi, m.name, w.sweep);
    RTLPLAN_THROW_UNLESS(w.lift >= 0 && std::isfinite(w.lift), m.name, w.lift);
    RTLPLAN_THROW_UNLESS(Unit(w.side) && Unit(w.up), m.name, w.side.norm(), w.up.norm());
    RTLPLAN_THROW_UNLESS(Perpendicular(w.side, w.up) && Perpendicular(w.side, w.travel) &&
                             Perpendicular(w.up, w.travel),
                         m.name, w.side.dot(w.up), w.side.dot(w.travel), w.up.dot(w.travel));
  }
  if (m.turn) {
    const TurnShape& t = *m.turn;
    RTLPLAN_THROW_UNLESS(t.base.coeffs().allFinite() && std::abs(t.base.norm() - 1.0) < 1e-6,
                         m.name, t.base.norm());
    RTLPLAN_THROW_UNLESS(Finite(t.amplitude) && Finite(t.phase), m.name);
    RTLPLAN_THROW_UNLESS((t.amplitude.array() >= 0).all() && t.amplitude.maxCoeff() <= kMaxTurn,
                         m.name, t.amplitude.transpose());
    RTLPLAN_THROW_UNLESS(t.phase.cwiseAbs().maxCoeff() <= 2 * kPi, m.name, t.phase.transpose());
    RTLPLAN_THROW_UNLESS(t.count >= 1 && t.count <= kMaxPatternCount, m.name, t.count);
  }
}

}  // namespace

Vec3 PatternPoint(const MotionPattern& pattern, double phi) noexcept {
  if (const auto* g = std::get_if<StrokesShape>(&pattern.shape)) return StrokesPoint(*g, phi);
  return WrapPoint(std::get<WrapShape>(pattern.shape), phi);
}

Quat PatternOrientation(const MotionPattern& pattern, double phi) noexcept {
  if (!pattern.turn) return Quat(0.0, 1.0, 0.0, 0.0);
  const TurnShape& t = *pattern.turn;
  Vec3 r;
  for (int a = 0; a < 3; ++a) r[a] = t.amplitude[a] * std::sin(t.count * phi + t.phase[a]);
  return t.base * ExpMap(r);
}

Vec3 NominalPath(const MotionPattern& pattern, double s) noexcept {
  return PatternPoint(pattern, 2 * kPi * s);
}

std::uint64_t Fnv1a64(std::string_view text) noexcept {
  std::uint64_t h = 14695981039346656037ULL;
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ULL;
  }
  return h;
}

std::uint64_t DemoSeed(std::string_view name, std::uint64_t seed) noexcept {
  return SplitMix64(SplitMix64(seed) ^ Fnv1a64(name));
}

std::vector<ds::Demonstration> GenerateDemonstrations(const MotionPattern& pattern, int count,
                                                      std::uint64_t seed, int samples) {
  if (count < 1 || samples < 2)
    throw std::invalid_argument("GenerateDemonstrations: count >= 1, samples >= 2");
  CheckPattern(pattern);
  Draws rng(DemoSeed(pattern.name, seed));
  // The centroid of the path, for scaling about it.
  Vec3 centre = Vec3::Zero();
  for (int i = 0; i < 64; ++i) centre += NominalPath(pattern, i / 64.0) / 64.0;
  std::vector<ds::Demonstration> demos;
  for (int d = 0; d < count; ++d) {
    ds::Demonstration demo;
    demo.source = pattern.name + "#" + std::to_string(d);
    demo.duration = pattern.duration * std::clamp(1.0 + 0.05 * rng.Normal(), 0.85, 1.15);
    // Timing warp φ(s) = 2πs + Σ ε_k (sin(2πks + p_k) − sin p_k): φ(0) = 0, φ(1) = 2π,
    // monotone since ε_1 + 2ε_2 < 1. Kept small (≤ 0.01 rad): a
    // larger warp would make a time-aligned RMSE measure the demonstrator, not the model.
    const double e1 = 0.002 + 0.004 * rng.Uniform(), e2 = 0.003 * rng.Uniform();
    const double p1 = 2 * kPi * rng.Uniform(), p2 = 2 * kPi * rng.Uniform();
    const double offset_x = 0.001 * rng.Normal(), offset_y = 0.001 * rng.Normal();
    const Vec3 offset(offset_x, offset_y, 0.0);
    const double scale = 1.0 + 0.005 * rng.Normal();
    double freq[3][3], amp[3][3], phase[3][3];
    for (int a = 0; a < 3; ++a) {
      for (int k = 0; k < 3; ++k) {
        freq[a][k] = 7.0 + 5.0 * rng.Uniform();
        amp[a][k] = 0.0004 / std::sqrt(3.0) * (0.5 + rng.Uniform());
        phase[a][k] = 2 * kPi * rng.Uniform();
      }
    }
    for (int i = 0; i < samples; ++i) {
      // Sample-time jitter (±3 ms of a recorder's clock), except at the ends of the period.
      const double jitter = i == 0 || i == samples - 1 ? 0.0 : 0.003 * (2 * rng.Uniform() - 1);
      const double s = static_cast<double>(i) / (samples - 1) + jitter / demo.duration;
      const double phi = 2 * kPi * s + e1 * (std::sin(2 * kPi * s + p1) - std::sin(p1)) +
                         e2 * (std::sin(4 * kPi * s + p2) - std::sin(p2));
      Vec3 p = PatternPoint(pattern, phi);
      // Scale and shift in the horizontal plane, so surfaces keep their height.
      p.head<2>() = centre.head<2>() + scale * (p.head<2>() - centre.head<2>()) + offset.head<2>();
      const double t = s * demo.duration;
      for (int a = 0; a < 3; ++a) {
        double tremor = 0.00015 * rng.Normal();
        for (int k = 0; k < 3; ++k)
          tremor += amp[a][k] * std::sin(2 * kPi * freq[a][k] * t + phase[a][k]);
        p[a] += tremor;
      }
      demo.position.push_back(p);
      if (pattern.turn) {
        // The turn at the same (warped) phase, with 3 mrad of tremor per axis, each sample
        // in the hemisphere of the previous.
        const Vec3 shake(0.003 * rng.Normal(), 0.003 * rng.Normal(), 0.003 * rng.Normal());
        Quat q = PatternOrientation(pattern, phi) * ExpMap(shake);
        if (!demo.orientation.empty()) {
          const Eigen::Vector4d& b = demo.orientation.back();
          if (q.w() * b[0] + q.x() * b[1] + q.y() * b[2] + q.z() * b[3] < 0) q.coeffs() *= -1.0;
        }
        demo.orientation.emplace_back(q.w(), q.x(), q.y(), q.z());
      } else {
        demo.orientation.emplace_back(0.0, 1.0, 0.0, 0.0);  // tool pointing down (w, x, y, z)
      }
    }
    demos.push_back(std::move(demo));
  }
  return demos;
}

}  // namespace rtlplan::learn
