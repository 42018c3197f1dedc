#pragma once
/// @file
/// Files from outside, read and written with every failure said. Reading has a bound on
/// the size, and only a regular file is read: a directory, a device (/dev/zero), a FIFO or
/// a socket is refused by name before anything is opened or read, so a reader never
/// blocks on a pipe nor reads a device for ever (what is opened is checked again, so a
/// file swapped for a FIFO in between is refused too). Writing checks every step, the
/// close included, so a full disk (/dev/full) or a closed stream is an error, never lost
/// output.
///
/// Allocates: the text and the messages.  Throws: only std::bad_alloc.
#include <cstddef>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "rtlplan/core/diagnostic.h"

namespace rtlplan {

/// Why `path` is not a regular file that can be opened for reading, as words that follow
/// "it is" / "cannot open": "no such file", "a directory", "a FIFO (a named pipe), not a
/// regular file", "a device, not a regular file", "a socket, not a regular file", "a loop
/// of symbolic links", "permission denied", "an empty path"; "" when it is a regular file.
/// Never opens the file (a FIFO would block), never blocks.
std::string FileProblem(const std::string& path);

/// FileProblem's words as the end of a sentence about the file: "does not exist", "is a
/// directory", "is a FIFO (a named pipe), not a regular file", "cannot be read: permission
/// denied".
std::string FileProblemSentence(const std::string& problem);

/// Reads `path` whole into `bytes`; false (and a diagnostic) when it cannot.
/// `what` names the file's role in the messages ("the spec", "the model weights").
bool ReadFileBounded(const std::string& path, std::size_t max_bytes, std::string& bytes,
                     std::vector<Diagnostic>& diagnostics, const std::string& what = "the file");

/// Reads a stream that is already open (standard input: '-') whole, at most `max_bytes`;
/// false and `error` when it is closed (`<&-`), cannot be read, or holds more.
bool ReadDescriptorBounded(int fd, std::size_t max_bytes, std::string& bytes, std::string& error);

/// Writes `bytes` to `path`, created or truncated; false and `error` ("cannot write
/// PATH: No space left on device") when opening, writing or closing fails, or the path
/// is empty.
bool WriteFileChecked(const std::string& path, std::string_view bytes, std::string& error);

/// Flushes `out` and says whether everything written to it got out: false (and `error`,
/// "No space left on device", "Bad file descriptor" for a closed standard output) when
/// the stream failed or the flush did. For the end of a command's output.
bool FlushChecked(std::ostream& out, std::string& error);

}  // namespace rtlplan
