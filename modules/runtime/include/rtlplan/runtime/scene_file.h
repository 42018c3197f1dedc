#pragma once
/// @file
/// Scene files: a task's surroundings in YAML (the format is documented field by
/// field in docs/scene-format.md), read into a sim::Scene with every mistake
/// located (file, line, column) and nothing silently ignored or guessed.
///
///     scene: whiteboard
///     workspace: {min: [0.15, -0.7, -0.8], max: [0.8, 0.7, 0.8]}
///     bodies:
///       board:
///         box: {center: [0.45, 0, 0.015], half: [0.2, 0.5, 0.005]}
///         color: [0.95, 0.95, 0.95]
///         contact: true
///         wipeable: {cell: 0.005, pad_radius: 0.03, latency: 0.3}
///         obstacle: {margin: -0.01}
///     holdables:
///       eraser: {lands_on: board, picked_by: eraser, drop_force: 25}
///     choices:
///       side: {options: [left, right], initial: left}
///     targets:
///       stain: {stain: board}
///       eraser: {holdable: eraser}
///     observations:
///       eraser: {holding: eraser}
///       left: {choice: side, is: left}
///       stain: {dirty: board}
///       at_stain: {near: stain, within: 0.05}
///     random:
///       stain: {on: board, radius: [0.02, 0.03]}
///       choose: side
///       drop: eraser
///
/// Bounds: coordinates within ±10 m, sizes in (0, 10] m, at most 64 bodies, 16
/// holdables, timers, flags, choices and people (each with at most 8 bodies), 64
/// targets and observations, `motion::kMaxBarriers` obstacles, coverage maps of at
/// most 4,000,000 cells, latencies in [0, 60] s.
///
/// Allocates: yes.  Throws: only std::bad_alloc.
#include <string>
#include <string_view>

#include "rtlplan/core/result.h"
#include "rtlplan/sim/scene.h"
#include "rtlplan/yaml/yaml.h"

namespace rtlplan::runtime {

/// A scene from YAML text (or a file), with the `scene:` overrides among `overrides`.
Result<sim::Scene> LoadScene(std::string_view yaml, const std::string& path,
                             const std::vector<yaml::YamlOverride>& overrides = {});
Result<sim::Scene> LoadSceneFile(const std::string& path,
                                 const std::vector<yaml::YamlOverride>& overrides = {});

}  // namespace rtlplan::runtime
