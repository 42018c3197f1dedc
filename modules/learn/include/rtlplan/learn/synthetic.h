#pragma once
/// @file
/// Human-like synthetic demonstrations of the paper's motions, so that examples and
/// tests learn from data we may ship (the authors' files carry no licence,
/// docs/formats.md).
///
/// Each kind is one closed period of a smooth path in the robot base frame (m),
/// shaped after the authors' demos (docs/formats.md §2.3): on a flat board at
/// z = 0.02 (x 0.26–0.62 m), the left half y < 0 and the right half y > 0, wiping in
/// three zig-zag strokes in contact and returning lifted through the air; a 6 cm
/// stain wiped the same way in short strokes; and on a mannequin, the legs and hands
/// (cylinders the pad wraps around on the way out, lifted 6 cm on the way back) and
/// the back (a curved surface, strokes up in contact and back down lifted).
/// No path crosses itself: a field of position alone (a Neural ODE, a phase curve)
/// cannot follow a self-crossing loop, and a lifted return keeps the strokes apart.
///
/// A person demonstrating is not a machine, so each demo gets
/// - its own duration (±5 %), a smooth timing warp (phase off by up to 0.01 rad) and
///   ±3 ms jitter of the sample times;
/// - a small offset and scale of the whole path (1 mm, 0.5 % rms);
/// - tremor: a few sinusoids at 7–12 Hz of ~0.4 mm, plus 0.15 mm sensor noise.
/// The same seed gives the same demos.
/// Allocates: yes.  Throws: std::invalid_argument on an unknown kind name.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "rtlplan/ds/demonstration.h"

namespace rtlplan::learn {

enum class MotionKind { kWipeLeft, kWipeRight, kWipeStain, kLegs, kHands, kBack };

/// "wipe_left", "wipe_right", "wipe_stain", "legs", "hands", "back".
std::string_view MotionKindName(MotionKind kind) noexcept;
/// @throws std::invalid_argument naming the known kinds.
MotionKind ParseMotionKind(std::string_view name);
/// Every kind, in declaration order.
std::vector<MotionKind> AllMotionKinds();

/// The nominal (noise-free) path at normalised time s ∈ [0, 1], and its period T.
Vec3 NominalPath(MotionKind kind, double s) noexcept;
double NominalDuration(MotionKind kind) noexcept;

/// `count` demos of `samples` points each, uniform in normalised time.
std::vector<ds::Demonstration> GenerateDemonstrations(MotionKind kind, int count,
                                                      std::uint64_t seed, int samples = 200);

}  // namespace rtlplan::learn
