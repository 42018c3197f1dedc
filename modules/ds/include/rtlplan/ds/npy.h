#pragma once
/// @file
/// Streams of NumPy `.npy` v1.0 records written back to back in one file: the
/// container of the authors' demonstrations (`trajectory_data_*.npy`) and trained
/// models (`*.eqx`, `equinox.tree_serialise_leaves`), docs/formats.md §1.
///
/// Each record: the magic `\x93NUMPY`, version 1.0, a little-endian uint16 header
/// length, an ASCII dict `{'descr': '<f4', 'fortran_order': False, 'shape': (…), }`,
/// then the data in C order. Readers loop to the end of the file; there is no
/// end marker. Supported element types: `<f4` and `<f8` (what the files hold).
///
/// Errors name the file, the record (0-based) and its byte offset; a malformed file
/// never crashes the reader and never yields a partial array. Bounds: a file of at
/// most `kMaxNpyBytes`, at most 32 dimensions; a record's element count is computed
/// without overflow and must fit in the bytes that follow its header.
/// Allocates: yes.  Throws: no (std::bad_alloc aside).
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "rtlplan/core/result.h"

namespace rtlplan::ds {

inline constexpr std::size_t kMaxNpyBytes = std::size_t{256} << 20;  ///< 256 MiB

/// One array of a stream; values widened to double.
struct NpyArray {
  std::vector<std::int64_t> shape;  ///< () for a scalar, (n,) for a vector, …
  std::vector<double> data;         ///< prod(shape) values, C order
  bool float64 = false;             ///< stored as <f8 (else <f4)
  std::size_t offset = 0;           ///< byte offset of the record in its file (on read)
  std::size_t data_offset = 0;      ///< byte offset of its first value in its file (on read)

  std::int64_t size() const noexcept;
  /// "(2, 1, 200, 7)" as NumPy prints shapes.
  std::string ShapeString() const;
};

/// Parses every record of `bytes`; `source` names the file in diagnostics.
Result<std::vector<NpyArray>> ParseNpyStream(std::string_view bytes, std::string_view source);
/// Reads and parses a file.
Result<std::vector<NpyArray>> ReadNpyFile(const std::string& path);

/// Serialises the arrays back to back, each as <f4 or <f8 per `float64`, with a
/// header padded so the data start on a 64-byte boundary (as NumPy writes).
std::string WriteNpyStream(const std::vector<NpyArray>& arrays);
/// Writes the stream to a file; false (and a diagnostic in `error`) on failure.
bool WriteNpyFile(const std::string& path, const std::vector<NpyArray>& arrays,
                  std::string* error = nullptr);

}  // namespace rtlplan::ds
