// libFuzzer target for timelines (`rtlplan plan --events`), against a fixed spec.
#include <cstdint>
#include <string_view>

#include "fuzz_util.h"
#include "rtlplan/spec/spec.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rtlplan;
  if (size > (1 << 18)) return 0;
  static const spec::Spec s = spec::LoadSpec(
                                  "uncontrollable: {hot: '', cold: ''}\n"
                                  "controllable: {stir: {motion: s}, press: {reach: [0.4, 0, 0.1]}}\n"
                                  "formula: G(hot -> stir) & G(!hot -> F press) & G(cold -> !stir)\n")
                                  .value();
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const Result<spec::Timeline> r = spec::LoadTimeline(text, s, "fuzz.yaml");
  fuzz::CheckDiagnostics("timeline_load_fuzzer", r.diagnostics(), r.ok(), "fuzz.yaml", text);
  if (!r.ok()) return 0;
  const spec::Timeline& t = r.value();
  if (!(t.rate > 0) || !(t.duration > 0) || t.rate * t.duration > spec::Timeline::kMaxTicks + 1.0)
    fuzz::Fail("timeline_load_fuzzer", "a loaded timeline outside its bounds", text);
  return 0;
}
