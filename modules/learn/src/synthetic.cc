#include "rtlplan/learn/synthetic.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <random>
#include <stdexcept>
#include <vector>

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
  if (m.recording) {
    const RecordingShape& r = *m.recording;
    RTLPLAN_THROW_UNLESS(std::isfinite(r.speed_ratio) && r.speed_ratio >= 1 && r.speed_ratio <= 100,
                         m.name, r.speed_ratio);
    RTLPLAN_THROW_UNLESS(
        r.pauses >= 0 && r.pauses <= 10 && r.pause_samples >= 1 && r.pause_samples <= 20, m.name,
        r.pauses, r.pause_samples);
    RTLPLAN_THROW_UNLESS(r.gap_min >= 0 && r.gap_min <= r.gap_max && r.gap_max <= 0.2, m.name,
                         r.gap_min, r.gap_max);
    RTLPLAN_THROW_UNLESS(r.extent_begin >= 0 && r.extent_begin < 1 &&
                             r.extent_end > r.extent_begin && r.extent_end <= r.extent_begin + 1,
                         m.name, r.extent_begin, r.extent_end);
    RTLPLAN_THROW_UNLESS(r.samples == 0 || (r.samples >= 2 && r.samples <= 10000), m.name,
                         r.samples);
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

// The pace of a recorded demo (RecordingShape): the pattern's phase as a function of the
// fraction u ∈ [0, 1] of the time spent moving, from a table of the time taken to reach
// each of a fine grid of phases over [begin, end]. The speed is the two-thirds power law
// raised to the power that makes its range `ratio` (a path of constant curvature slows
// once per period, at `slow_phase`), eased in and out at the ends of an open stroke.
class Pace {
 public:
  Pace(const MotionPattern& m, double begin, double end, double ratio, double slow_phase, bool open,
       bool rest)
      : begin_(begin), end_(end) {
    constexpr int kGrid = 4096;
    const double step = (end - begin) / kGrid, h = 1e-4;
    std::vector<double> length(kGrid + 1), raw(kGrid + 1);
    for (int j = 0; j <= kGrid; ++j) {
      const double phi = begin + j * step;
      const Vec3 a = PatternPoint(m, phi - h), b = PatternPoint(m, phi),
                 c = PatternPoint(m, phi + h);
      const Vec3 d1 = (c - a) / (2 * h), d2 = (c - 2 * b + a) / (h * h);
      const double g = d1.norm();
      const double bend = g > 1e-9 ? d1.cross(d2).norm() / (g * g * g) : 0.0;
      length[static_cast<std::size_t>(j)] = g;
      raw[static_cast<std::size_t>(j)] = std::pow(std::min(bend, 1e4) + 1.0, -1.0 / 3.0);
    }
    const auto [lo, hi] = std::minmax_element(raw.begin(), raw.end());
    if (*hi < 1.05 * *lo) {  // no bends to slow at: once per period
      for (int j = 0; j <= kGrid; ++j)
        raw[static_cast<std::size_t>(j)] = std::exp(0.5 * std::cos(begin + j * step - slow_phase));
    }
    // The pace from the slowest (1/ratio) to the fastest (1) in proportion to the law's.
    const auto [lo2, hi2] = std::minmax_element(raw.begin(), raw.end());
    const double low = *lo2, span = *hi2 - *lo2;
    time_.assign(kGrid + 1, 0.0);
    double previous = 0;
    for (int j = 0; j <= kGrid; ++j) {
      const double w = span > 0 ? (raw[static_cast<std::size_t>(j)] - low) / span : 1.0;
      double v = 1.0 / ratio + (1.0 - 1.0 / ratio) * w;
      if (open) {
        v *= std::sqrt(std::max(std::sin(kPi * j / kGrid), 0.0)) + 0.01;
      } else if (rest) {  // eased from and to a twentieth of the pace over 8 % at each end
        const double u = std::min(1.0, std::min(j, kGrid - j) / (0.08 * kGrid));
        v *= 0.05 + 0.95 * u * u * (3 - 2 * u);
      }
      const double rate = length[static_cast<std::size_t>(j)] / v;  // dt/dφ
      if (j > 0)
        time_[static_cast<std::size_t>(j)] =
            time_[static_cast<std::size_t>(j - 1)] + 0.5 * (previous + rate) * step;
      previous = rate;
    }
  }
  // The time taken from `begin` to phase φ (table units), φ within [begin, end].
  double TimeAt(double phi) const {
    const double x = (phi - begin_) / (end_ - begin_) * static_cast<double>(time_.size() - 1);
    const auto j = std::min(static_cast<std::size_t>(std::max(x, 0.0)), time_.size() - 2);
    const double w = std::clamp(x - static_cast<double>(j), 0.0, 1.0);
    return (1 - w) * time_[j] + w * time_[j + 1];
  }
  double total() const { return time_.back(); }
  // The phase reached after the fraction u of the whole time.
  double Phase(double u) const {
    const double t = std::clamp(u, 0.0, 1.0) * time_.back();
    const auto it = std::upper_bound(time_.begin(), time_.end(), t);
    const auto j = static_cast<std::size_t>(
        std::clamp<std::ptrdiff_t>(it - time_.begin() - 1, 0, std::ssize(time_) - 2));
    const double span = time_[j + 1] - time_[j];
    const double w = span > 0 ? (t - time_[j]) / span : 0.0;
    const double step = (end_ - begin_) / static_cast<double>(time_.size() - 1);
    return begin_ + (static_cast<double>(j) + w) * step;
  }

 private:
  double begin_, end_;
  std::vector<double> time_;
};

// How one demo of a recorded pattern is recorded: its phase per moving sample, which
// samples repeat the one before (pauses), its duration, and the drift that opens its gap.
struct RecordedTiming {
  std::vector<double> phase;  // per sample (a repeated sample: that of the one it repeats)
  std::vector<bool> repeat;   // the recorder repeated the previous sample
  std::vector<double> time;   // s, per sample, from the start
  double duration = 0;        // s, as recorded (pauses included)
  Vec3 drift = Vec3::Zero();  // m, across the path at the end
  bool late_drift = false;    // the drift grows over the last 40 % only (else evenly)
};

RecordedTiming Record(const MotionPattern& m, const RecordingShape& r, int samples, double period,
                      Draws& rng) {
  RecordedTiming out;
  const double ratio = 1.0 + (r.speed_ratio - 1.0) * std::exp(0.15 * rng.Normal());
  const double slow_phase = 2 * kPi * rng.Uniform();
  const double begin = 2 * kPi * r.extent_begin;
  double end = 2 * kPi * r.extent_end;
  const bool open = r.open();
  // A loop's gap: along the path by stopping short or running on, across it by drift.
  if (!open && r.gap_max > 0) {
    const double gap = r.gap_min + (r.gap_max - r.gap_min) * rng.Uniform();
    const double along = rng.Uniform(), sign = rng.Uniform() < 0.5 ? -1.0 : 1.0;
    const double h = 1e-4;
    const Vec3 tangent = (PatternPoint(m, end + h) - PatternPoint(m, end - h)) / (2 * h);
    const Vec3 closed_end = PatternPoint(m, end);
    end += sign * along * gap / std::max(tangent.norm(), 1e-6);
    // The drift across the path that makes the end miss the start by `gap` exactly (the
    // part along it is a chord of the path, no longer than the gap).
    const Vec3 chord = PatternPoint(m, end) - closed_end;
    Vec3 across(rng.Normal(), rng.Normal(), rng.Normal());
    const Vec3 t = tangent.normalized();
    across -= across.dot(t) * t;
    across.normalize();
    const double b = chord.dot(across);
    out.drift = (-b + std::sqrt(std::max(0.0, b * b - chord.squaredNorm() + gap * gap))) * across;
    out.late_drift = rng.Uniform() < 0.5;
  }
  const Pace pace(m, begin, open ? end : std::max(end, begin + 2 * kPi), ratio, slow_phase, open,
                  r.rest);
  const double moving = open ? period : period * pace.TimeAt(end) / pace.TimeAt(begin + 2 * kPi);
  // Pauses: after which moving samples the recorder repeats one.
  const int paused = r.pauses * r.pause_samples;
  const int moves = samples - paused;
  RTLPLAN_THROW_UNLESS(moves >= std::max(2, samples / 2), m.name, samples, paused);
  std::vector<int> pause_after;
  for (int k = 0; k < r.pauses; ++k)
    pause_after.push_back(std::min(moves - 1, static_cast<int>(rng.Uniform() * moves)));
  std::sort(pause_after.begin(), pause_after.end());
  out.duration = moves > 1 ? moving * (samples - 1) / (moves - 1) : moving;
  const double dt = out.duration / (samples - 1);
  const double whole = pace.TimeAt(end);
  std::size_t next_pause = 0;
  for (int k = 0; k < moves; ++k) {
    const double u = static_cast<double>(k) / (moves - 1);
    out.phase.push_back(pace.Phase(u * whole / pace.total()));
    out.repeat.push_back(false);
    out.time.push_back(static_cast<double>(out.time.size()) * dt);
    while (next_pause < pause_after.size() && pause_after[next_pause] == k) {
      for (int j = 0; j < r.pause_samples; ++j) {
        out.phase.push_back(out.phase.back());
        out.repeat.push_back(true);
        out.time.push_back(static_cast<double>(out.time.size()) * dt);
      }
      ++next_pause;
    }
  }
  return out;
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
  if (samples == 0)
    samples =
        pattern.recording && pattern.recording->samples > 0 ? pattern.recording->samples : 200;
  if (count < 1 || samples < 2)
    throw std::invalid_argument("GenerateDemonstrations: count >= 1, samples >= 2");
  CheckPattern(pattern);
  Draws rng(DemoSeed(pattern.name, seed));
  // A recording's draws come from a stream of their own: without one, the demos are
  // those of the even pace, draw for draw.
  Draws recorder(DemoSeed(pattern.name + "/recording", seed));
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
    // A recorded pattern's pace, pauses and gap replace the timing warp.
    std::optional<RecordedTiming> recorded;
    if (pattern.recording) {
      recorded = Record(pattern, *pattern.recording, samples, demo.duration, recorder);
      demo.duration = recorded->duration;
    }
    for (int i = 0; i < samples; ++i) {
      const auto at = static_cast<std::size_t>(i);
      if (recorded && recorded->repeat[at]) {  // paused: the recorder repeats its sample
        demo.position.push_back(demo.position.back());
        demo.orientation.push_back(demo.orientation.back());
        continue;
      }
      // Sample-time jitter (±3 ms of a recorder's clock), except at the ends of the period.
      const double jitter = i == 0 || i == samples - 1 ? 0.0 : 0.003 * (2 * rng.Uniform() - 1);
      double phi = 0, t = 0;
      if (recorded) {
        // Between the neighbouring samples' phases, by the jitter's share of an interval.
        const double dt = demo.duration / (samples - 1);
        const double w = jitter / dt;
        const std::size_t other =
            w >= 0 ? std::min(at + 1, recorded->phase.size() - 1) : (at > 0 ? at - 1 : 0);
        phi = recorded->phase[at] + std::abs(w) * (recorded->phase[other] - recorded->phase[at]);
        t = recorded->time[at] + jitter;
      } else {
        const double s = static_cast<double>(i) / (samples - 1) + jitter / demo.duration;
        phi = 2 * kPi * s + e1 * (std::sin(2 * kPi * s + p1) - std::sin(p1)) +
              e2 * (std::sin(4 * kPi * s + p2) - std::sin(p2));
        t = s * demo.duration;
      }
      Vec3 p = PatternPoint(pattern, phi);
      // Scale and shift in the horizontal plane, so surfaces keep their height.
      p.head<2>() = centre.head<2>() + scale * (p.head<2>() - centre.head<2>()) + offset.head<2>();
      if (recorded) {  // the hand's drift across the path, evenly or late
        const double s = static_cast<double>(i) / (samples - 1);
        const double u = recorded->late_drift ? std::clamp((s - 0.6) / 0.4, 0.0, 1.0) : s;
        p += (recorded->late_drift ? u * u * (3 - 2 * u) : u) * recorded->drift;
      }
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
