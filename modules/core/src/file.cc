#include "rtlplan/core/file.h"

#include <filesystem>
#include <fstream>

namespace rtlplan {

bool ReadFileBounded(const std::string& path, std::size_t max_bytes, std::string& bytes,
                     std::vector<Diagnostic>& diagnostics, const std::string& what) {
  auto fail = [&](std::string message) {
    Diagnostic d;
    d.source = path;
    d.message = std::move(message);
    diagnostics.push_back(std::move(d));
    return false;
  };
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(st)) return fail("cannot open " + what + " (no such file)");
  if (std::filesystem::is_directory(st)) return fail("cannot read " + what + ": it is a directory");
  if (!std::filesystem::is_regular_file(st)) {
    return fail("cannot read " + what + ": it is not a regular file (a device or a pipe)");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail("cannot open " + what);
  bytes.clear();
  char buffer[65536];
  while (in) {
    in.read(buffer, sizeof buffer);
    bytes.append(buffer, static_cast<std::size_t>(in.gcount()));
    if (bytes.size() > max_bytes) {
      return fail(what + " has more than " + std::to_string(max_bytes) + " bytes; it is not read");
    }
  }
  return true;
}

}  // namespace rtlplan
