#pragma once
/// @file
/// A scenario: everything `rtlplan run` needs for one closed-loop episode.
///
///     name: whiteboard, Fig. 4
///     spec: whiteboard/whiteboard.yaml       # relative to this file
///     world: whiteboard                      # or mannequin
///     plant: kinematic                       # or mujoco
///     duration: 60                           # s
///     start: ready                           # or seven joint angles [q1, ..., q7]
///     motions:                               # the spec's motion names → model files
///       wipe_left: models/wipe_left.json
///       wipe_stain: {model: models/wipe_stain.json, at: stain}   # moved onto a target
///     press: 0.03                            # m/s into a surface while wiping on it
///     reach: {epsilon: 0.05, speed: 0.2}     # defaults for reach behaviours (the spec's win)
///     events:                                # the timeline, in world terms
///       - {t: 0, choose: left}
///       - {t: 12, stain: [0.45, 0.25], radius: 0.03}
///       - {t: 30, drop_eraser: true}
///       - {t: 40, push: [0, 20, 0], duration: 0.3}
///       - {t: 50, person: enter}             # mannequin: gesture: back|none, dry_towel: true
///     random: {seed: 1, stains: 2, drops: 1, pushes: 2, choices: 2, gestures: 1, persons: 1}
///
/// Random events are drawn from the seed at load time (uniform times between 5 % and
/// 75 % of the episode, so that each can be dealt with before the end; places on the
/// board), so a scenario and a seed are one fixed schedule.
/// Every problem comes back as a Diagnostic with line and column.
/// Allocates: yes.  Throws: only std::bad_alloc.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "rtlplan/control/panda.h"
#include "rtlplan/core/result.h"
#include "rtlplan/sim/world.h"

namespace rtlplan::runtime {

struct MotionBinding {
  std::string model;   ///< path of the model file (resolved against the scenario's folder)
  std::string anchor;  ///< named world target the motion is moved onto ("" = where learned)
  SourceLocation where;  ///< the binding in the scenario file
};

struct RandomEvents {
  static constexpr int kMaxCount = 1000;  ///< events of one kind, at most
  std::uint64_t seed = 1;
  int stains = 0, drops = 0, pushes = 0, choices = 0, gestures = 0, persons = 0, dries = 0;
};

/// Bounds (each checked with a located error): duration in (0, 3600] s, at most
/// 10,000 scripted events and 1,000 random events of each kind, event times within
/// the episode, pushes within ±200 N for at most 10 s, stain radii in [1 mm, 20 cm],
/// the start pose within the Panda's joint limits, `press` in [0, 0.2] m/s.
struct Scenario {
  static constexpr double kMaxDuration = 3600.0;
  static constexpr std::size_t kMaxEvents = 10000;
  std::string source;  ///< the scenario file
  SourceLocation spec_where, world_where, plant_where;  ///< where the file says them
  std::string name;
  std::string spec;  ///< resolved path
  std::string world = "whiteboard";
  std::string plant = "kinematic";
  double duration = 60.0;
  control::Joint7 start = control::PandaReadyPose();
  std::map<std::string, MotionBinding> motions;
  double press = 0.03;  ///< m/s
  double reach_epsilon = 0.05, reach_speed = 0.2;
  std::vector<sim::WorldEvent> scripted;  ///< the timeline as written
  RandomEvents random;
  std::vector<sim::WorldEvent> events;  ///< scripted and random, sorted by time
};

Result<Scenario> LoadScenario(std::string_view yaml, const std::string& path);
Result<Scenario> LoadScenarioFile(const std::string& path);

/// Rebuilds `events` from `scripted` and a fresh draw of `random` (after changing
/// the seed or the duration).
void DrawEvents(Scenario& scenario);

/// Draws the random events of `random` for `world` over `duration` (sorted).
std::vector<sim::WorldEvent> DrawRandomEvents(const RandomEvents& random, std::string_view world,
                                              double duration);

}  // namespace rtlplan::runtime
