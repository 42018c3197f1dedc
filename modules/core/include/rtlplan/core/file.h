#pragma once
/// @file
/// Reading a file from outside with a bound on its size: what is not a regular
/// file (a directory, /dev/zero, a pipe) or is larger than the bound is refused
/// with a diagnostic naming the file, before anything is read into memory.
///
/// Allocates: the text.  Throws: only std::bad_alloc.
#include <cstddef>
#include <string>
#include <vector>

#include "rtlplan/core/diagnostic.h"

namespace rtlplan {

/// Reads `path` whole into `bytes`; false (and a diagnostic) when it cannot.
/// `what` names the file's role in the messages ("the spec", "the model weights").
bool ReadFileBounded(const std::string& path, std::size_t max_bytes, std::string& bytes,
                     std::vector<Diagnostic>& diagnostics, const std::string& what = "the file");

}  // namespace rtlplan
