#pragma once
/// @file
/// Human-like synthetic demonstrations of a motion pattern given as data, so that
/// examples and tests learn from data we may ship (the authors' files carry no
/// licence, docs/formats.md) and any lab can make demos of its own task
/// without C++: the patterns come from a recipe file (demo_recipe.h).
///
/// A pattern is one closed period of a smooth path in the robot base frame (m),
/// with φ ∈ [0, 2π] its phase and Lift(φ) = max(0, −sin φ)², which is 0 in the
/// first half (φ ∈ [0, π], in contact) and a C¹ bump in the second (the return).
/// Two shapes:
///
/// - strokes: n back-and-forth strokes while travelling across, then back lifted,
///       q(φ) = c + sin(nφ)·S − cos(φ)·Tr
///       p(φ) = q + ẑ·(lift·Lift(φ) + kx·(q_x − c_x)² + ky·(q_y − c_y)²)
///   with c the centre, S the stroke vector (half the stroke, and its direction),
///   Tr the travel vector (half the way across), and [kx, ky] the curvature of the
///   surface the strokes run on (z follows it; 0 for a flat surface). A closed
///   circle of radius r (a stir) is strokes with n = 1, S = (r, 0, 0),
///   Tr = (0, r, 0) and lift 0: p = c + r·(sin φ, −cos φ, 0). No separate kind.
/// - wrap: around a cylinder (a limb) whose axis runs along Tr through c, the pad
///   swinging round it n times on the way out and lifted off it on the way back,
///       θ = sweep·sin(nφ),  r = radius + lift·Lift(φ),
///       p(φ) = c − cos(φ)·Tr + r·(sin θ·side + cos θ·up)
///   where side and up are unit vectors, perpendicular to each other and to Tr:
///   only then is r the pad's distance from the axis, so that the contact half
///   stays on the surface of radius `radius` (a side with a component along Tr
///   would push the pad into the limb or off it as θ changes). With Tr = 0 the
///   pad swings on the spot round the axis side × up.
///
/// A field of position alone (a Neural ODE, a phase curve) cannot follow a
/// self-crossing loop: a pattern should not cross itself (a lifted return keeps the
/// strokes apart). That is the recipe author's part; it is not checked.
///
/// A person demonstrating is not a machine, so each demo gets
/// - its own duration (±5 %, clamped to ±15 %), a smooth timing warp (phase off by
///   up to 0.01 rad) and ±3 ms jitter of the sample times;
/// - a small offset and scale of the whole path in the horizontal plane about its
///   centroid (1 mm, 0.5 % rms), so that surfaces keep their height;
/// - tremor: three sinusoids per axis at 7–12 Hz, ~0.4 mm together, plus 0.15 mm
///   sensor noise.
///
/// Reproducible: the random draws of a motion come from a 64-bit Mersenne Twister
/// seeded with `DemoSeed(name, seed)` (the caller's seed mixed with the FNV-1a hash
/// of the motion's name) and turned into uniform and normal numbers by our own
/// code, not by std:: distributions (whose algorithms differ between standard
/// libraries). The same name and seed thus give the same draws on any machine, and
/// the same demos up to the last-bit rounding of the platform's sin, cos and log.
/// These demos differ from those of the previous generator (a fixed list of
/// motions, each seeded by its place in the list): the CSVs shipped in
/// examples/demos came from that one, so regenerating them gives other noise.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "rtlplan/core/math.h"
#include "rtlplan/ds/demonstration.h"

namespace rtlplan::learn {

/// Back-and-forth strokes across a (possibly curved) surface; see the file comment.
struct StrokesShape {
  Vec3 center = Vec3::Zero();  ///< c, m
  Vec3 stroke = Vec3::Zero();  ///< S: half a stroke and its direction, m
  int count = 1;               ///< n: strokes per period, 1..kMaxPatternCount
  Vec3 travel = Vec3::Zero();  ///< Tr: half the way across and its direction, m
  double lift = 0.0;           ///< height of the lifted return, m (>= 0)
  double curvature_x = 0.0;    ///< kx: z += kx (x − c_x)², 1/m
  double curvature_y = 0.0;    ///< ky: z += ky (y − c_y)², 1/m
};

/// Wrapping around a cylinder whose axis runs along `travel`; see the file comment.
struct WrapShape {
  Vec3 center = Vec3::Zero();  ///< c: a point of the axis, m
  Vec3 travel = Vec3::Zero();  ///< Tr: half the way along the axis, m
  Vec3 side = Vec3::UnitX();   ///< unit, ⊥ up and ⊥ Tr: where θ = π/2 points
  Vec3 up = Vec3::UnitZ();     ///< unit, ⊥ side and ⊥ Tr: where θ = 0 points
  double radius = 0.05;        ///< of the cylinder, m (> 0)
  double sweep = 0.5;          ///< half the angle swept round it, rad, [0, π]
  int count = 1;               ///< n: swings per period, 1..kMaxPatternCount
  double lift = 0.0;           ///< radial lift of the return, m (>= 0)
};

/// How the tool turns along a pattern (demos of a full-pose motion: a stir's tilt, a
/// scoop's turn of the spoon), in the frame of `base`:
///     q(φ) = base ⊗ Exp(r(φ)),   r_a(φ) = amplitude_a · sin(count·φ + phase_a)
/// for each axis a of the tool's frame. Without a turn the tool points down,
/// q = (0, 1, 0, 0). The demos' quaternions get 3 mrad of tremor per axis.
struct TurnShape {
  Quat base = Quat(0.0, 1.0, 0.0, 0.0);  ///< unit, w first
  Vec3 amplitude = Vec3::Zero();         ///< rad, each in [0, kMaxTurn]
  Vec3 phase = Vec3::Zero();             ///< rad, each within ±2π
  int count = 1;                         ///< turns per period, 1..kMaxPatternCount
};
inline constexpr double kMaxTurn = 1.5;  ///< rad: the largest turn amplitude per axis

/// How the demos were recorded, when they should look like a lab's recordings of an
/// arm rather than the even pace above (docs/learning.md §9): given, it replaces the
/// timing warp of the file comment (the draws of a pattern without it are unchanged).
///
/// - speed: a person slows where the path bends (the two-thirds power law, v ∝ κ^(−1/3))
///   and hurries along straight stretches; the pace runs from the slowest to the fastest,
///   `speed_ratio` times as fast, in proportion to that law's (so most of the path goes
///   at a good pace, slowing at the bends: the authors' wiping_left runs at 0.13 m/s on
///   average, 0.016 at the slowest, 0.22 at the fastest) (each demo's ratio drawn within
///   ±15 % of it; a path of constant curvature, a circle, slows and hurries once
///   per period instead). An open stroke starts and ends at rest; so does a loop with
///   `rest` (the demonstrator starts from rest and stops at the end, easing over the
///   first and last 8 % of the period from and to a twentieth of the pace).
/// - pauses: `pauses` times per demo, at random places, the arm stops for
///   `pause_samples` sample intervals and the recorder repeats the sample it had,
///   exactly (the demo's duration includes the pauses); a pause after the last moving
///   sample is the recorder running on after the arm stopped.
/// - gap: a loop's recording ends `gap_min`–`gap_max` m from its start (drawn per demo):
///   partly because it stops a little short of the start or runs on past it (along the
///   path), partly because the hand drifted (across it), in a random mix.
/// - extent: the part of the period demonstrated, [extent_begin, extent_end] in periods;
///   less than a whole period is an open stroke, one way (e.g. [0, 0.5]: the contact half
///   of a stroke pattern, from −travel to +travel). Its duration is the stroke's.
/// - samples: the demos' sample count (0: the caller's); the authors' files hold 200 per
///   demo, their cooking task 100.
struct RecordingShape {
  double speed_ratio = 1.0;   ///< fastest over slowest speed, [1, 100]; 1: the pattern's pace
  int pauses = 0;             ///< per demo, 0..10
  int pause_samples = 1;      ///< samples repeated at each pause, 1..20
  double gap_min = 0.0;       ///< m, [0, 0.2]; a loop's end from its start, at least
  double gap_max = 0.0;       ///< m, [gap_min, 0.2]; at most
  double extent_begin = 0.0;  ///< periods, [0, 1)
  double extent_end = 1.0;    ///< periods, (extent_begin, extent_begin + 1]
  int samples = 0;            ///< per demo, 0 or 2..10000
  bool rest = false;          ///< a loop starts and ends at rest (an open stroke always does)
  /// An open stroke: less than a whole period is demonstrated.
  bool open() const noexcept { return extent_end - extent_begin < 1.0 - 1e-9; }
};

/// What a learned model of a pattern's demos must reach (the regression suite of
/// docs/learning.md §9 reads it; `rtlplan demos` does not use it). 0: not checked.
struct FitTarget {
  double rmse = 0.0;              ///< m, one period (one stroke) against each demo, at most
  double period_error = 0.0;      ///< a loop's period against the demos', relative, at most
  double orientation_rmse = 0.0;  ///< rad, full pose, at most
};

/// One motion to demonstrate: a name (the demos' file names), its period and its path.
struct MotionPattern {
  std::string name;                             ///< [A-Za-z0-9_-], 1 to 64 characters
  double duration = 10.0;                       ///< T, s, in (0, kMaxPatternDuration]
  std::variant<StrokesShape, WrapShape> shape;  ///< the path
  std::optional<TurnShape> turn;                ///< how the tool turns (none: held down)
  std::optional<RecordingShape> recording;      ///< recorded like a lab's arm (none: even pace)
  std::optional<FitTarget> check;               ///< what a learned model must reach
};

inline constexpr int kMaxPatternCount = 20;           ///< strokes or swings per period
inline constexpr double kMaxPatternDuration = 600.0;  ///< s

/// The noise-free path at phase φ (any real; 2π-periodic). Allocates: no.
Vec3 PatternPoint(const MotionPattern& pattern, double phi) noexcept;

/// The noise-free orientation at phase φ (tool down without a turn). Allocates: no.
Quat PatternOrientation(const MotionPattern& pattern, double phi) noexcept;
/// The noise-free path at normalised time s ∈ [0, 1]: PatternPoint(2π s).
Vec3 NominalPath(const MotionPattern& pattern, double s) noexcept;

/// 64-bit FNV-1a of the bytes of `text` (offset basis 14695981039346656037,
/// prime 1099511628211): a hash that is the same on every machine.
std::uint64_t Fnv1a64(std::string_view text) noexcept;

/// The seed of a motion's random draws: `seed` and Fnv1a64(name), mixed by SplitMix64.
std::uint64_t DemoSeed(std::string_view name, std::uint64_t seed) noexcept;

/// `count` demos of `samples` points each (0: the pattern's recording.samples, else
/// 200), uniform in normalised time, with the noise model of the file comment and the
/// pattern's recording; demo d's source is "<name>#d".
/// Allocates: yes.
/// @throws std::invalid_argument for count < 1, samples < 2, or a pattern outside
///   the bounds above (what LoadDemoRecipes guarantees): a duration not in
///   (0, kMaxPatternDuration], a count not in 1..kMaxPatternCount, a value that is
///   not finite, a negative lift, a radius <= 0, a sweep outside [0, π], wrap
///   vectors that are not unit and perpendicular as required, or a recording outside
///   the bounds of RecordingShape.
std::vector<ds::Demonstration> GenerateDemonstrations(const MotionPattern& pattern, int count,
                                                      std::uint64_t seed, int samples = 0);

}  // namespace rtlplan::learn
