// libFuzzer target for recordings (rtlplan serve --replay): located errors, bounded
// sizes, no crash; a recording that reads gives the page valid JSON with as many
// frames as it says, the first of them whole.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz_util.h"
#include "rtlplan/runtime/recording.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rtlplan;
  if (size > (1 << 18)) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const Result<runtime::Recording> r = runtime::ParseRecording(text, "recording.jsonl");
  fuzz::CheckDiagnostics("recording_read_fuzzer", r.diagnostics(), r.ok(), "recording.jsonl", text);
  if (!r.ok()) return 0;
  const nlohmann::json page = nlohmann::json::parse(r.value().json, nullptr, false);
  if (page.is_discarded()) fuzz::Fail("recording_read_fuzzer", "the page's JSON is not JSON", text);
  if (!page["frames"].is_array() || page["frames"].size() != r.value().frames ||
      r.value().frames == 0)
    fuzz::Fail("recording_read_fuzzer", "the page's frames are not the ones counted", text);
  for (const char* k : {"visuals", "set", "enabled"})
    if (!page["frames"][0].contains(k))
      fuzz::Fail("recording_read_fuzzer", "a first frame that is not whole", text);
  return 0;
}
