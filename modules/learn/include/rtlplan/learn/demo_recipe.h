#pragma once
/// @file
/// Demo recipe files: the motion patterns to make synthetic demonstrations of
/// (synthetic.h), in YAML, read with every mistake located (file, line, column)
/// and nothing guessed:
///
///     motions:
///       wipe_left:                  # the file names: wipe_left_1.csv, ...
///         duration: 14.7            # T, s
///         strokes: {center: [0.44, -0.28, 0.02], stroke: [0.13, 0, 0], count: 3,
///                   travel: [0, -0.18, 0], lift: 0.15}
///       back:
///         duration: 5.4
///         strokes: {center: [0.45, 0.12, 0.25], stroke: [0, 0.06, 0], count: 2,
///                   travel: [0.15, 0, 0], lift: 0.08, curvature: [0, -1.5]}
///       legs:
///         duration: 7.3
///         wrap: {center: [0.42, -0.3, 0.15], travel: [0, 0.2, 0], side: [1, 0, 0],
///                radius: 0.07, sweep: 0.6, count: 3, lift: 0.06}
///
/// A motion has a `duration` and exactly one shape:
/// - `strokes`: `center`, `stroke`, `count`, `travel` (required), `lift` (default 0),
///   `curvature` [kx, ky] (default [0, 0]);
/// - `wrap`: `center`, `travel`, `side`, `radius`, `sweep`, `count` (required),
///   `up` (default [0, 0, 1]), `lift` (default 0). `side` and `up` are directions
///   (normalised here; not zero) and must be perpendicular to each other and to
///   `travel` (within 1e-6 of a right angle's cosine), since only then does the
///   pad stay at `radius` from the axis (synthetic.h).
///
/// and, for demos of a full-pose motion, optionally how the tool turns (synthetic.h's
/// TurnShape): `turn: {base: [w, x, y, z], amplitude: [ax, ay, az], phase: [...],
/// count: n}` — `amplitude` required, each in [0, 1.5] rad; `base` a unit quaternion
/// (default tool down, [0, 1, 0, 0]); `phase` within ±2π (default 0); `count` 1..20
/// (default 1).
///
/// Optionally too, how the demos were recorded (synthetic.h's RecordingShape: demos that
/// look like a lab's recordings rather than an even pace): `recording: {speed_ratio: r,
/// pauses: n, pause_samples: k, gap: g | [min, max], extent: [begin, end], samples: N,
/// rest: true|false}` — `speed_ratio` in [1, 100] (default 1), `pauses` 0..10 (0),
/// `pause_samples` 1..20 (1), at most 100 repeated samples in all, `gap` in [0, 0.2] m
/// (0; a loop's only), `extent` in periods, begin in [0, 1), end after it and at most a
/// period later ([0, 1]), `samples` 2..10000 (0: the caller's), `rest` (false); and what
/// a model learned from them must reach (FitTarget, read by the regression suite of
/// docs/learning.md §9): `check: {rmse: m, period_error: fraction, orientation_rmse:
/// rad}`, each in [1e-6, 1] (rad: [1e-6, 3]).
///
/// Bounds: at most 64 motions; names of 1 to 64 characters of [A-Za-z0-9_-], each
/// once, and not `all` (the word for every motion of a file); coordinates (center,
/// side, up) within ±10 m; stroke and travel vectors of length ≤ 2 m; lift in
/// [0, 2] m; radius in (0, 2] m; sweep in [0, π] rad; count in 1..20; duration in
/// (0, 600] s; curvature within ±100 1/m. A path that does not move (strokes with
/// zero stroke and travel, a wrap with zero sweep and travel) is refused.
///
/// Allocates: yes.  Throws: only std::bad_alloc.
#include <string>
#include <string_view>
#include <vector>

#include "rtlplan/core/result.h"
#include "rtlplan/learn/synthetic.h"

namespace rtlplan::learn {

inline constexpr std::size_t kMaxRecipeMotions = 64;

/// The motions of a recipe file, in the file's order.
Result<std::vector<MotionPattern>> LoadDemoRecipes(std::string_view yaml, const std::string& path);
/// The same, reading the file (refused over yaml::YamlReader::kMaxBytes).
Result<std::vector<MotionPattern>> LoadDemoRecipesFile(const std::string& path);

}  // namespace rtlplan::learn
