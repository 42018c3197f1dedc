#include "rtlplan/ds/npy.h"

#include "rtlplan/core/file.h"

#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

namespace rtlplan::ds {

namespace {

static_assert(std::endian::native == std::endian::little, "the .npy reader assumes little-endian");

constexpr std::string_view kMagic = "\x93NUMPY";
constexpr std::int64_t kMaxDimension = std::int64_t{1} << 40;
constexpr int kMaxRank = 32;

Diagnostic Error(std::string_view source, std::string message) {
  Diagnostic d;
  d.source = std::string(source);
  d.message = std::move(message);
  return d;
}

// A tiny tokenizer for the header dict: finds the value text of a key.
bool FindValue(std::string_view header, std::string_view key, std::string_view& value) {
  for (const char quote : {'\'', '"'}) {
    const std::string quoted = std::string(1, quote) + std::string(key) + quote;
    const std::size_t at = header.find(quoted);
    if (at == std::string_view::npos) continue;
    std::size_t colon = header.find(':', at + quoted.size());
    if (colon == std::string_view::npos) return false;
    value = header.substr(colon + 1);
    std::size_t start = value.find_first_not_of(" \t");
    if (start == std::string_view::npos) return false;
    value = value.substr(start);
    return true;
  }
  return false;
}

// Parses "(2, 1, 200, 7)", "(200,)", "()" into dimensions.
bool ParseShape(std::string_view text, std::vector<std::int64_t>& shape) {
  if (text.empty() || text[0] != '(') return false;
  const std::size_t close = text.find(')');
  if (close == std::string_view::npos) return false;
  std::string_view inner = text.substr(1, close - 1);
  shape.clear();
  std::size_t i = 0;
  while (i < inner.size()) {
    while (i < inner.size() && (inner[i] == ' ' || inner[i] == ',')) ++i;
    if (i >= inner.size()) break;
    std::int64_t v = 0;
    std::size_t digits = 0;
    while (i < inner.size() && inner[i] >= '0' && inner[i] <= '9') {
      v = v * 10 + (inner[i] - '0');
      if (v > kMaxDimension) return false;
      ++i;
      ++digits;
    }
    if (i < inner.size() && inner[i] == 'L') ++i;  // Python 2 longs
    if (digits == 0) return false;
    shape.push_back(v);
    if (shape.size() > static_cast<std::size_t>(kMaxRank)) return false;
    while (i < inner.size() && inner[i] == ' ') ++i;
    if (i < inner.size() && inner[i] != ',') return false;
  }
  return true;
}

}  // namespace

std::int64_t NpyArray::size() const noexcept {
  std::int64_t n = 1;
  for (const std::int64_t d : shape) n *= d;
  return n;
}

std::string NpyArray::ShapeString() const {
  std::string s = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) {
    if (i > 0) s += ", ";
    s += std::to_string(shape[i]);
  }
  if (shape.size() == 1) s += ",";
  return s + ")";
}

Result<std::vector<NpyArray>> ParseNpyStream(std::string_view bytes, std::string_view source) {
  std::vector<NpyArray> out;
  std::size_t pos = 0;
  int record = 0;
  auto fail = [&](const std::string& what) {
    return Result<std::vector<NpyArray>>::Failure(
        {Error(source, "record " + std::to_string(record) + " at byte " + std::to_string(pos) +
                           ": " + what)});
  };
  if (bytes.empty()) return fail("empty file: expected at least one .npy record");
  while (pos < bytes.size()) {
    if (bytes.size() - pos < 10) return fail("truncated record header");
    if (bytes.substr(pos, 6) != kMagic) return fail("not a .npy record (bad magic)");
    const auto major = static_cast<unsigned char>(bytes[pos + 6]);
    std::size_t header_len = 0, prefix = 10;
    if (major == 1) {
      header_len = static_cast<unsigned char>(bytes[pos + 8]) |
                   (static_cast<std::size_t>(static_cast<unsigned char>(bytes[pos + 9])) << 8);
    } else if (major == 2 || major == 3) {
      if (bytes.size() - pos < 12) return fail("truncated record header");
      prefix = 12;
      for (int k = 0; k < 4; ++k)
        header_len |= static_cast<std::size_t>(static_cast<unsigned char>(bytes[pos + 8 + k]))
                      << (8 * k);
    } else {
      return fail("unsupported .npy version " + std::to_string(major));
    }
    if (bytes.size() - pos - prefix < header_len) return fail("truncated header dict");
    const std::string_view header = bytes.substr(pos + prefix, header_len);
    NpyArray a;
    a.offset = pos;
    std::string_view descr, fortran, shape_text;
    if (!FindValue(header, "descr", descr)) return fail("header has no 'descr'");
    if (descr.starts_with("'<f4'") || descr.starts_with("\"<f4\"")) {
      a.float64 = false;
    } else if (descr.starts_with("'<f8'") || descr.starts_with("\"<f8\"")) {
      a.float64 = true;
    } else {
      return fail("unsupported element type " + std::string(descr.substr(0, descr.find(','))) +
                  " (expected '<f4' or '<f8')");
    }
    if (FindValue(header, "fortran_order", fortran) && fortran.starts_with("True"))
      return fail("Fortran-order arrays are not supported");
    if (!FindValue(header, "shape", shape_text) || !ParseShape(shape_text, a.shape))
      return fail("header has no readable 'shape'");
    // The element count, multiplied without overflow and checked against the bytes
    // that follow before anything is allocated.
    const std::size_t item = a.float64 ? 8 : 4;
    const std::size_t data_at = pos + prefix + header_len;
    const std::size_t left = bytes.size() - data_at;
    std::size_t n = 1;
    bool fits = true;
    for (const std::int64_t d : a.shape) {
      const auto du = static_cast<std::size_t>(d);
      if (du != 0 && n > left / item / du) fits = false;
      n = fits ? n * du : 0;
      if (!fits) break;
    }
    if (!fits) {
      return fail("data truncated: shape " + a.ShapeString() + " needs more bytes than the " +
                  std::to_string(left) + " left");
    }
    const std::size_t nbytes = n * item;
    a.data.resize(static_cast<std::size_t>(n));
    for (std::size_t i = 0; i < a.data.size(); ++i) {
      if (a.float64) {
        double v;
        std::memcpy(&v, bytes.data() + data_at + 8 * i, 8);
        a.data[i] = v;
      } else {
        float v;
        std::memcpy(&v, bytes.data() + data_at + 4 * i, 4);
        a.data[i] = v;
      }
    }
    out.push_back(std::move(a));
    pos = data_at + nbytes;
    ++record;
  }
  return out;
}

Result<std::vector<NpyArray>> ReadNpyFile(const std::string& path) {
  std::string bytes;
  std::vector<Diagnostic> diags;
  if (!ReadFileBounded(path, kMaxNpyBytes, bytes, diags, "the .npy file")) {
    return Result<std::vector<NpyArray>>::Failure(std::move(diags));
  }
  return ParseNpyStream(bytes, path);
}

std::string WriteNpyStream(const std::vector<NpyArray>& arrays) {
  std::string out;
  for (const NpyArray& a : arrays) {
    std::string header = std::string("{'descr': '") + (a.float64 ? "<f8" : "<f4") +
                         "', 'fortran_order': False, 'shape': " + a.ShapeString() + ", }";
    // Pad with spaces and end with '\n' so that 10 + len is a multiple of 64.
    const std::size_t total = 10 + header.size() + 1;
    header.append((64 - total % 64) % 64, ' ');
    header += '\n';
    out += kMagic;
    out += '\x01';
    out += '\x00';
    out += static_cast<char>(header.size() & 0xff);
    out += static_cast<char>((header.size() >> 8) & 0xff);
    out += header;
    for (const double v : a.data) {
      if (a.float64) {
        char b[8];
        std::memcpy(b, &v, 8);
        out.append(b, 8);
      } else {
        const float f = static_cast<float>(v);
        char b[4];
        std::memcpy(b, &f, 4);
        out.append(b, 4);
      }
    }
  }
  return out;
}

bool WriteNpyFile(const std::string& path, const std::vector<NpyArray>& arrays,
                  std::string* error) {
  std::string why;
  if (WriteFileChecked(path, WriteNpyStream(arrays), why)) return true;
  if (error) *error = why;
  return false;
}

}  // namespace rtlplan::ds
