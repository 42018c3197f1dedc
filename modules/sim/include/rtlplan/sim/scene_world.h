#pragma once
/// @file
/// The world of any scene (scene.h), simulated for the closed loop.
///
/// What it does, kind by kind:
/// - wipeable bodies keep a coverage map over their top face: a stain dirties the
///   cells within its radius, and a cell is clean once the pad (a disc of the
///   wipeable's pad radius) swept over it in contact with that body; a stain is gone
///   when less than `remove_below` of its cells are left. The camera reports a stain
///   `latency` seconds after it appeared and its removal as long after it went;
/// - a holdable held by the gripper follows the tool; a push harder than its drop
///   force knocks it out (once per push), and it lands `throw_distance` along the
///   push, on the top of the body it falls onto; the completed reach to its target
///   closes the gripper on it after `pickup_delay`;
/// - a timer runs for its duration from its start (a completed reach to its
///   `started_by` target), and a `dry` event stops it;
/// - flags are set and cleared by events and by completed reaches;
/// - a person is present between `enter` and `leave`; once served (a completed
///   reach to `served_by` while present) they leave after `leaves_after`. Their
///   bodies are obstacles while present and move with `move` events, as do bodies;
/// - pushes add their force to the tool while they last.
/// Observations with a latency report what held that long ago.
///
/// Allocates: at construction and in Apply.  The per-tick functions do not.
#include <memory>

#include "rtlplan/sim/world.h"

namespace rtlplan::sim {

/// The world of `scene` (checked by its loader: names resolve, sizes are bounded).
/// @throws std::invalid_argument on a scene whose references do not resolve.
std::unique_ptr<World> MakeSceneWorld(const Scene& scene);

}  // namespace rtlplan::sim
