// The .npy-stream reader and writer: round trips, the odd shapes of the authors'
// files, and malformed input that must give a diagnostic, never a crash.
#include "rtlplan/ds/npy.h"

#include <gtest/gtest.h>

#include <random>

#include "ds_test_util.h"

namespace rtlplan::ds {
namespace {

NpyArray Make(std::vector<std::int64_t> shape, bool float64, double start) {
  NpyArray a;
  a.shape = std::move(shape);
  a.float64 = float64;
  for (std::int64_t i = 0; i < a.size(); ++i)
    a.data.push_back(start + 0.25 * static_cast<double>(i));
  return a;
}

TEST(Npy, RoundTripsAStreamOfRecordsWithTheAuthorsShapes) {
  // The shapes of trajectory_data_*.npy: (D, 1, N, 7), (N,), (D, 1, 1), (3, 2), and a scalar.
  const std::vector<NpyArray> arrays = {Make({2, 1, 5, 7}, false, 0.0), Make({5}, false, 1.0),
                                        Make({2, 1, 1}, false, 0.5), Make({3, 2}, true, -1.0),
                                        Make({}, true, 7.0)};
  const std::string bytes = WriteNpyStream(arrays);
  const Result<std::vector<NpyArray>> back = ParseNpyStream(bytes, "mem.npy");
  ASSERT_TRUE(back.ok()) << (back.diagnostics().empty() ? "" : back.diagnostics()[0].message);
  ASSERT_EQ(back.value().size(), arrays.size());
  for (std::size_t k = 0; k < arrays.size(); ++k) {
    EXPECT_EQ(back.value()[k].shape, arrays[k].shape) << k;
    EXPECT_EQ(back.value()[k].float64, arrays[k].float64) << k;
    EXPECT_EQ(back.value()[k].data, arrays[k].data) << k;  // exact in float32 for these values
  }
  EXPECT_EQ(back.value()[1].ShapeString(), "(5,)");
  EXPECT_EQ(back.value()[0].ShapeString(), "(2, 1, 5, 7)");
  // Headers end at a 64-byte boundary of the record, as NumPy writes them.
  const std::size_t header_len =
      static_cast<unsigned char>(bytes[8]) +
      256 * static_cast<std::size_t>(static_cast<unsigned char>(bytes[9]));
  EXPECT_EQ((10 + header_len) % 64, 0u);
}

TEST(Npy, ReadsHeadersWrittenByOtherTools) {
  // Double quotes, no trailing comma in a 1-tuple's neighbour, fortran_order first,
  // extra spaces, a 3-tuple (1, 1, 1): the tokenizer is tolerant.
  std::string header = "{\"fortran_order\": False, \"shape\": ( 1 ,1, 1 ), \"descr\": \"<f8\"}";
  header += std::string(118 - header.size() - 1, ' ') + "\n";
  std::string bytes = "\x93NUMPY";
  bytes += '\x01';
  bytes += '\x00';
  bytes += static_cast<char>(header.size());
  bytes += '\x00';
  bytes += header;
  const double v = 14.71;
  bytes.append(reinterpret_cast<const char*>(&v), 8);
  const auto r = ParseNpyStream(bytes, "x.npy");
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.value()[0].shape, (std::vector<std::int64_t>{1, 1, 1}));
  EXPECT_DOUBLE_EQ(r.value()[0].data[0], 14.71);
}

TEST(Npy, MalformedStreamsGiveDiagnosticsNamingRecordAndByte) {
  const std::string good = WriteNpyStream({Make({4}, false, 0), Make({2, 2}, false, 0)});
  struct Case {
    std::string bytes;
    std::string expect;
  };
  std::string bad_descr = good;
  bad_descr.replace(bad_descr.find("<f4"), 3, "<i8");
  std::string bad_shape = good;
  bad_shape.replace(bad_shape.find("(4,)"), 4, "(x4)");
  const std::vector<Case> cases = {
      {"", "empty file"},
      {"hello world", "bad magic"},
      {good.substr(0, good.size() - 3), "data truncated"},
      {good + "\x93NUM", "record 2 at byte"},
      {bad_descr, "unsupported element type '<i8'"},
      {bad_shape, "'shape' must be a tuple of sizes"},
  };
  for (const Case& c : cases) {
    const auto r = ParseNpyStream(c.bytes, "bad.npy");
    ASSERT_FALSE(r.ok()) << c.expect;
    ASSERT_EQ(r.diagnostics().size(), 1u);
    EXPECT_EQ(r.diagnostics()[0].source, "bad.npy");
    EXPECT_NE(r.diagnostics()[0].message.find(c.expect), std::string::npos)
        << r.diagnostics()[0].message;
  }
}

TEST(Npy, RandomBytesNeverCrashTheReader) {
  const std::string good = WriteNpyStream({Make({3, 2}, false, 0), Make({2}, true, 0)});
  std::mt19937_64 rng(3);
  for (int i = 0; i < 2000; ++i) {
    std::string b = good;
    const int flips = 1 + static_cast<int>(rng() % 4);
    for (int k = 0; k < flips; ++k) b[rng() % b.size()] = static_cast<char>(rng());
    if (rng() % 3 == 0) b.resize(rng() % b.size());
    const auto r = ParseNpyStream(b, "fuzz.npy");
    if (r.ok()) {
      for (const NpyArray& a : r.value())
        EXPECT_EQ(static_cast<std::int64_t>(a.data.size()), a.size());
    }
  }
}

}  // namespace
}  // namespace rtlplan::ds

namespace rtlplan::ds {
namespace {

// A record whose header declares `shape`, followed by `data_bytes` bytes.
std::string Record(const std::string& shape, std::size_t data_bytes) {
  return test::NpyRecord("{'descr': '<f8', 'fortran_order': False, 'shape': " + shape + ", }",
                         data_bytes);
}

// A declared shape whose element count overflows wrapped to 0 and the reader
// read past the end (SIGSEGV); a huge shape died in vector::resize with no file name.
TEST(Npy, DeclaredShapesAreCheckedAgainstTheBytesWithoutOverflow) {
  for (const std::string& shape :
       {std::string("(4294967296, 4294967296, 4294967296)"),
        std::string("(1099511627776, 1099511627776)"), std::string("(3037000500, 3037000500)"),
        std::string("(2147483648, 8)"), std::string("(16,)")}) {
    const Result<std::vector<NpyArray>> r = ParseNpyStream(Record(shape, 64), "big.npy");
    ASSERT_FALSE(r.ok()) << shape;
    EXPECT_EQ(r.diagnostics()[0].source, "big.npy");
    EXPECT_NE(r.diagnostics()[0].message.find("data truncated"), std::string::npos)
        << r.diagnostics()[0].message;
  }
  // Exactly enough bytes: read; a zero dimension: an empty array.
  EXPECT_TRUE(ParseNpyStream(Record("(8,)", 64), "ok.npy").ok());
  const auto empty = ParseNpyStream(Record("(0, 1099511627776)", 0), "empty.npy");
  ASSERT_TRUE(empty.ok());
  EXPECT_TRUE(empty.value()[0].data.empty());
  // More than 32 dimensions is refused.
  std::string deep = "(1";
  for (int i = 1; i < 40; ++i) deep += ", 1";
  EXPECT_FALSE(ParseNpyStream(Record(deep + ")", 8), "r.npy").ok());
}

TEST(Npy, FilesThatAreNotRegularAreRefusedByName) {
  const Result<std::vector<NpyArray>> dir = ReadNpyFile("/tmp");
  ASSERT_FALSE(dir.ok());
  EXPECT_EQ(dir.diagnostics()[0].source, "/tmp");
  EXPECT_NE(dir.diagnostics()[0].message.find("is a directory"), std::string::npos);
  const Result<std::vector<NpyArray>> zero = ReadNpyFile("/dev/zero");
  ASSERT_FALSE(zero.ok());
  EXPECT_NE(zero.diagnostics()[0].message.find("not a regular file"), std::string::npos);
}

}  // namespace
}  // namespace rtlplan::ds
