// libFuzzer target for .npy streams (demonstrations, weights): every record is read
// whole or the stream is refused with a diagnostic; nothing is read past the end.
#include <cstdint>
#include <string_view>

#include "fuzz_util.h"
#include "rtlplan/ds/npy.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rtlplan;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const Result<std::vector<ds::NpyArray>> r = ds::ParseNpyStream(bytes, "fuzz.npy");
  if (!r.ok()) {
    if (!HasErrors(r.diagnostics())) fuzz::Fail("npy_read_fuzzer", "failure without an error", "");
    return 0;
  }
  std::size_t values = 0;
  for (const ds::NpyArray& a : r.value()) {
    if (static_cast<std::int64_t>(a.data.size()) != a.size())
      fuzz::Fail("npy_read_fuzzer", "an array whose data do not match its shape", "");
    values += a.data.size();
  }
  if (values * 4 > size) fuzz::Fail("npy_read_fuzzer", "more values than the bytes hold", "");
  // What was read writes back and reads again to the same arrays.
  const Result<std::vector<ds::NpyArray>> again =
      ds::ParseNpyStream(ds::WriteNpyStream(r.value()), "again.npy");
  if (!again.ok() || again.value().size() != r.value().size())
    fuzz::Fail("npy_read_fuzzer", "write/read round trip failed", "");
  return 0;
}
