#pragma once
/// @file
/// A key given twice in one JSON object: JSON readers built on nlohmann::json keep the
/// last one silently (NumPy and browsers do too), so a request `{"type": "pause",
/// "type": "reset"}` or a sidecar with two `harmonics` means whatever the last one
/// says. Every reader of JSON from outside (model sidecars, recordings, the dashboard's
/// commands) refuses such text with the place of the second key.
///
/// The scan is iterative (no recursion, whatever the nesting), linear in the text, and
/// compares keys as decoded (`"t"` and `"\u0074"` are the same key). It expects text a
/// JSON parser accepted; on anything else it may miss a duplicate but never misbehaves.
///
/// Allocates: the keys of the open objects.  Throws: only std::bad_alloc.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace rtlplan {

struct DuplicateKey {
  std::string key;         ///< as decoded
  std::size_t offset = 0;  ///< byte offset of the second occurrence's opening quote
};

/// The first key that repeats within one object of `json`, if any.
std::optional<DuplicateKey> FindDuplicateKey(std::string_view json);

}  // namespace rtlplan
