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

// The header dict, read as NumPy writes it and nothing else: `{'descr': '<f8',
// 'fortran_order': False, 'shape': (2, 3), }`, each of the three keys once and no other
// (NumPy would take the last of two `descr`s), padded with spaces and ended by '\n'.
struct Header {
  std::string descr;
  bool fortran = false;
  std::vector<std::int64_t> shape;
};

class HeaderReader {
 public:
  explicit HeaderReader(std::string_view text) : t_(text) {}

  // An empty string, or what is wrong and `offset` (in the header) where.
  std::string Read(Header& h, std::size_t& offset) {
    if (t_.empty() || t_.back() != '\n') {
      offset = t_.size();
      return "the header dict does not end with a newline";
    }
    Blank();
    if (!Eat('{')) return Bad("expected the header dict's '{'", offset);
    bool seen[3] = {false, false, false};
    while (true) {
      Blank();
      if (Eat('}')) break;
      const std::size_t key_at = i_;
      std::string key;
      if (!String(key)) return Bad("expected a quoted key in the header dict", offset);
      const int k = key == "descr" ? 0 : key == "fortran_order" ? 1 : key == "shape" ? 2 : -1;
      if (k < 0) {
        i_ = key_at;
        return Bad("unexpected key '" + key +
                       "' in the header dict (NumPy writes descr, "
                       "fortran_order and shape)",
                   offset);
      }
      if (seen[k]) {
        i_ = key_at;
        return Bad("the header gives '" + key + "' twice", offset);
      }
      seen[k] = true;
      Blank();
      if (!Eat(':')) return Bad("expected ':' after '" + key + "'", offset);
      Blank();
      if (k == 0 && !String(h.descr)) return Bad("'descr' must be a quoted type", offset);
      if (k == 1) {
        if (t_.substr(i_, 4) == "True") {
          h.fortran = true;
          i_ += 4;
        } else if (t_.substr(i_, 5) == "False") {
          h.fortran = false;
          i_ += 5;
        } else {
          return Bad("'fortran_order' must be True or False", offset);
        }
      }
      if (k == 2 && !Shape(h.shape)) return Bad("'shape' must be a tuple of sizes", offset);
      Blank();
      if (Eat(',')) continue;
      Blank();
      if (Eat('}')) break;
      return Bad("expected ',' or '}' in the header dict", offset);
    }
    for (int k = 0; k < 3; ++k) {
      if (!seen[k]) {
        offset = i_;
        return std::string("the header has no '") +
               (k == 0   ? "descr"
                : k == 1 ? "fortran_order"
                         : "shape") +
               "'";
      }
    }
    // Then only the padding: spaces, and the final newline.
    while (i_ + 1 < t_.size() && t_[i_] == ' ') ++i_;
    if (i_ + 1 != t_.size()) return Bad("unexpected text after the header dict", offset);
    return "";
  }

 private:
  std::string Bad(std::string message, std::size_t& offset) const {
    offset = i_;
    return message;
  }
  void Blank() {
    while (i_ < t_.size() && (t_[i_] == ' ' || t_[i_] == '\t')) ++i_;
  }
  bool Eat(char c) {
    if (i_ >= t_.size() || t_[i_] != c) return false;
    ++i_;
    return true;
  }
  bool String(std::string& out) {
    if (i_ >= t_.size() || (t_[i_] != '\'' && t_[i_] != '"')) return false;
    const char quote = t_[i_];
    const std::size_t end = t_.find(quote, i_ + 1);
    if (end == std::string_view::npos) return false;
    out = std::string(t_.substr(i_ + 1, end - i_ - 1));
    i_ = end + 1;
    return true;
  }
  // "(2, 1, 200, 7)", "(200,)", "()"; Python 2's `L` after a size.
  bool Shape(std::vector<std::int64_t>& shape) {
    if (!Eat('(')) return false;
    shape.clear();
    while (true) {
      Blank();
      if (Eat(')')) return true;
      std::int64_t v = 0;
      std::size_t digits = 0;
      while (i_ < t_.size() && t_[i_] >= '0' && t_[i_] <= '9') {
        v = v * 10 + (t_[i_] - '0');
        if (v > kMaxDimension) return false;
        ++i_;
        ++digits;
      }
      if (digits == 0) return false;
      Eat('L');
      shape.push_back(v);
      if (shape.size() > static_cast<std::size_t>(kMaxRank)) return false;
      Blank();
      if (Eat(')')) return true;
      if (!Eat(',')) return false;
      if (shape.size() == 1) {  // "(200,)"
        Blank();
        if (Eat(')')) return true;
      }
    }
  }

  std::string_view t_;
  std::size_t i_ = 0;
};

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
    Header parsed;
    std::size_t at = 0;
    if (const std::string wrong = HeaderReader(header).Read(parsed, at); !wrong.empty()) {
      return Result<std::vector<NpyArray>>::Failure(
          {Error(source, "record " + std::to_string(record) + " at byte " +
                             std::to_string(pos + prefix + at) + ": " + wrong)});
    }
    if (parsed.descr == "<f4") {
      a.float64 = false;
    } else if (parsed.descr == "<f8") {
      a.float64 = true;
    } else {
      return fail("unsupported element type '" + parsed.descr + "' (expected '<f4' or '<f8')");
    }
    if (parsed.fortran) return fail("Fortran-order arrays are not supported");
    a.shape = parsed.shape;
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
    // A 0-d array (shape ()) has one element, which the loop above never weighed.
    if (fits && n > left / item) fits = false;
    if (!fits) {
      return fail("data truncated: shape " + a.ShapeString() + " needs more bytes than the " +
                  std::to_string(left) + " left");
    }
    const std::size_t nbytes = n * item;
    a.data_offset = data_at;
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
