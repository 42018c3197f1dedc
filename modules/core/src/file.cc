#include "rtlplan/core/file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace rtlplan {
namespace {

// The words for a file that is there but is not a regular file.
std::string KindProblem(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (a named pipe), not a regular file";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "a device, not a regular file";
  if (S_ISSOCK(mode)) return "a socket, not a regular file";
  return "not a regular file";
}

// The words for an errno of stat or open.
std::string ErrnoProblem(int error) {
  switch (error) {
    case ENOENT:
      return "no such file";
    case ENOTDIR:
      return "no such file (a part of its path is not a directory)";
    case ELOOP:
      return "a loop of symbolic links";
    case EACCES:
    case EPERM:
      return "permission denied";
    case ENAMETOOLONG:
      return "a name too long";
    default:
      return std::strerror(error);
  }
}

// Closes a descriptor when it goes out of scope.
struct Descriptor {
  int fd = -1;
  ~Descriptor() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

std::string FileProblem(const std::string& path) {
  if (path.empty()) return "an empty path";
  if (path.find('\0') != std::string::npos) return "a path with a NUL byte";
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return ErrnoProblem(errno);
  if (!S_ISREG(st.st_mode)) return KindProblem(st.st_mode);
  if (::access(path.c_str(), R_OK) != 0) return ErrnoProblem(errno);
  return "";
}

std::string FileProblemSentence(const std::string& problem) {
  if (problem.starts_with("no such file")) return "does not exist" + problem.substr(12);
  if (problem.starts_with("a ") || problem.starts_with("an ")) return "is " + problem;
  return "cannot be read: " + problem;
}

bool ReadFileBounded(const std::string& path, std::size_t max_bytes, std::string& bytes,
                     std::vector<Diagnostic>& diagnostics, const std::string& what) {
  auto fail = [&](std::string message) {
    Diagnostic d;
    d.source = path;
    d.message = std::move(message);
    diagnostics.push_back(std::move(d));
    return false;
  };
  // What it is, without opening it: a FIFO would block the open.
  const std::string problem = FileProblem(path);
  if (problem == "no such file") return fail("cannot open " + what + " (no such file)");
  if (problem == "a directory") return fail("cannot read " + what + ": it is a directory");
  if (problem.find("regular") != std::string::npos) {
    return fail("cannot read " + what + ": it is " + problem);
  }
  if (!problem.empty()) return fail("cannot open " + what + ": " + problem);
  // Opened without blocking, and checked again: it may have been swapped since.
  Descriptor file{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY)};
  if (file.fd < 0) return fail("cannot open " + what + ": " + ErrnoProblem(errno));
  struct stat st {};
  if (::fstat(file.fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    return fail("cannot read " + what + ": it is " + KindProblem(st.st_mode));
  }
  if (static_cast<std::uintmax_t>(st.st_size) > max_bytes) {
    return fail(what + " has more than " + std::to_string(max_bytes) + " bytes; it is not read");
  }
  std::string error;
  if (!ReadDescriptorBounded(file.fd, max_bytes, bytes, error)) {
    return fail(error.find("more than") == 0 ? what + " has " + error + "; it is not read"
                                             : "cannot read " + what + ": " + error);
  }
  return true;
}

bool ReadDescriptorBounded(int fd, std::size_t max_bytes, std::string& bytes, std::string& error) {
  bytes.clear();
  char buffer[65536];
  while (true) {
    const ssize_t got = ::read(fd, buffer, sizeof buffer);
    if (got < 0) {
      if (errno == EINTR) continue;
      error = std::strerror(errno);
      return false;
    }
    if (got == 0) return true;
    bytes.append(buffer, static_cast<std::size_t>(got));
    if (bytes.size() > max_bytes) {
      error = "more than " + std::to_string(max_bytes) + " bytes";
      return false;
    }
  }
}

bool WriteFileChecked(const std::string& path, std::string_view bytes, std::string& error) {
  auto fail = [&](const std::string& why) {
    error = "cannot write " + (path.empty() ? std::string("''") : path) + ": " + why;
    return false;
  };
  if (path.empty()) return fail("an empty path");
  Descriptor file{::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOCTTY, 0666)};
  if (file.fd < 0) return fail(errno == EISDIR ? "it is a directory" : std::strerror(errno));
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t wrote = ::write(file.fd, bytes.data() + done, bytes.size() - done);
    if (wrote < 0) {
      if (errno == EINTR) continue;
      return fail(std::strerror(errno));
    }
    done += static_cast<std::size_t>(wrote);
  }
  const int fd = file.fd;
  file.fd = -1;
  if (::close(fd) != 0) return fail(std::strerror(errno));
  return true;
}

bool FlushChecked(std::ostream& out, std::string& error) {
  errno = 0;
  out.flush();
  if (out.good()) return true;
  error = errno != 0 ? std::strerror(errno) : "a write failed";
  return false;
}

}  // namespace rtlplan
