// libFuzzer target for scenario files (`rtlplan run`): located errors, bounded
// schedules, no crash; the file is read as if it were examples/fuzz.yaml, so that
// relative paths reach the examples.
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz_util.h"
#include "rtlplan/runtime/scenario.h"

#ifndef RTLPLAN_SOURCE_DIR
#define RTLPLAN_SOURCE_DIR "."
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rtlplan;
  if (size > (1 << 18)) return 0;
  static const std::string path = std::string(RTLPLAN_SOURCE_DIR) + "/examples/fuzz.yaml";
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const Result<runtime::Scenario> r = runtime::LoadScenario(text, path);
  fuzz::CheckDiagnostics("scenario_load_fuzzer", r.diagnostics(), r.ok(), "fuzz.yaml", text);
  if (!r.ok()) return 0;
  const runtime::Scenario& s = r.value();
  if (!(s.duration > 0) || s.duration > runtime::Scenario::kMaxDuration ||
      s.events.size() > runtime::Scenario::kMaxEvents + 55 * runtime::RandomEvents::kMaxCount)
    fuzz::Fail("scenario_load_fuzzer", "a loaded scenario outside its bounds", text);
  return 0;
}
