// libFuzzer target for model sidecars (MODEL.json): the text is written next to a
// small valid weights file and loaded; it loads or fails with a diagnostic naming
// the file, never crashing (nesting, types, ranges, references to other files).
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "fuzz_util.h"
#include "rtlplan/ds/motion_model.h"
#include "rtlplan/ds/npy.h"

namespace {

// A scratch folder with m.npy: a 3-4-3 tanh network.
const std::filesystem::path& Scratch() {
  static const std::filesystem::path dir = [] {
    const auto d = std::filesystem::temp_directory_path() /
                   ("rtlplan_sidecar_fuzz_" + std::to_string(getpid()));
    std::filesystem::create_directories(d);
    std::vector<rtlplan::ds::NpyArray> arrays;
    for (const auto& shape : std::vector<std::vector<std::int64_t>>{{4, 3}, {4}, {3, 4}, {3}}) {
      rtlplan::ds::NpyArray a;
      a.shape = shape;
      a.data.assign(static_cast<std::size_t>(a.size()), 0.1);
      arrays.push_back(a);
    }
    rtlplan::ds::WriteNpyFile((d / "m.npy").string(), arrays);
    return d;
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rtlplan;
  if (size > (1 << 20)) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const std::filesystem::path json = Scratch() / "m.json";
  {
    std::ofstream out(json, std::ios::binary | std::ios::trunc);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
  }
  const Result<ds::MotionModel> r = ds::LoadMotionModel(json.string());
  if (!r.ok()) {
    if (!HasErrors(r.diagnostics())) fuzz::Fail("model_sidecar_fuzzer", "failure without an error", text);
    for (const Diagnostic& d : r.diagnostics()) {
      if (d.source.empty()) fuzz::Fail("model_sidecar_fuzzer", "a diagnostic naming no file", text);
    }
    return 0;
  }
  if (!r.value().motion) fuzz::Fail("model_sidecar_fuzzer", "a loaded model without a motion", text);
  (void)r.value().motion->Velocity(Vec3(0.4, 0.0, 0.1));
  return 0;
}
