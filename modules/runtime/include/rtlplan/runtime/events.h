#pragma once
/// @file
/// The world's events as text: one vocabulary, one codec, for the scenario files
/// (YAML), the dashboard's commands (JSON), the logs and the report.
///
/// An event says exactly one thing (with its parameters, and `t` in a scenario):
///
///     choose: OPTION            [choice: NAME]   an option of a choice (the choice is
///                                                the one that has it, unless named)
///     set: FLAG                 [value: BOOL]    set (default) or clear a flag
///     stain: [x, y]             [on: BODY] [radius: M]   a stain on a wipeable body
///     drop: HOLDABLE                             knock it out of the gripper
///     push: [fx, fy, fz]        [duration: S]    a push on the tool, N
///     move: BODY|PERSON/BODY    to: [x, y, z] [duration: S]   move a body there
///     dry: TIMER                                 stop a timer
///     enter: PERSON | leave: PERSON              a person comes or goes
///
/// Bounds: coordinates within ±10 m, radii in [1 mm, 20 cm], forces within ±200 N,
/// durations in [1 ms, 10 s] (moves: up to 600 s). Decoding checks the names
/// against the scene and the places against its geometry (World::Accepts).
///
/// Allocates: yes.  Throws: only std::bad_alloc.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rtlplan/sim/world.h"

namespace rtlplan::runtime {

/// The fields of one event as its source holds them (a YAML mapping, a JSON object);
/// a source reports its own mistakes with their place.
class EventFields {
 public:
  virtual ~EventFields() = default;
  virtual std::vector<std::string> Keys() const = 0;
  virtual bool Has(const std::string& key) const = 0;
  virtual std::optional<std::string> String(const std::string& key) = 0;
  virtual std::optional<double> Number(const std::string& key, double lo, double hi) = 0;
  virtual std::optional<std::vector<double>> Numbers(const std::string& key, std::size_t size,
                                                     double lo, double hi) = 0;
  virtual std::optional<bool> Bool(const std::string& key) = 0;
  /// A mistake about `key` ("" for the event as a whole).
  virtual void Error(const std::string& key, const std::string& message) = 0;
};

/// Decodes one event (its kind and parameters; not `t`) for `world`; false after
/// reporting through `fields`. Keys in `extra` (such as "t") are left to the caller.
bool DecodeEvent(EventFields& fields, const sim::World& world, sim::WorldEvent& out,
                 const std::vector<std::string>& extra = {});

/// Decodes one event from a JSON object's text in the same vocabulary ({"drop": "eraser"},
/// {"stain": [0.45, 0.25], "radius": 0.03}): false and the first mistake in `error` when
/// the text is not such an object or the event is wrong (the dashboard's commands, the
/// bridge's std_msgs/String events). At most kMaxJsonBytes; `t` is not read.
bool DecodeEventJson(std::string_view json, const sim::World& world, sim::WorldEvent& out,
                     std::string& error);
inline constexpr std::size_t kMaxJsonBytes = 4096;

/// One line for people: "stain on board at (0.45, 0.25), r 0.03 m".
std::string EventText(const sim::WorldEvent& e);

/// The event as a JSON object in the same vocabulary, with its time:
/// {"t": 12.5, "stain": [0.45, 0.25], "on": "board", "radius": 0.03}.
std::string EventJson(const sim::WorldEvent& e);

}  // namespace rtlplan::runtime
