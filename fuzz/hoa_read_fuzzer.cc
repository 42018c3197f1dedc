// libFuzzer target for the HOA reader (text from outside): any input must read
// or fail with diagnostics, never crash or hang; what reads must write and read
// back to the same automaton.
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "rtlplan/automata/io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rtlplan::automata;
  if (size > 8192) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  for (const bool state_based : {true, false}) {
    const rtlplan::Result<Automaton> r =
        ReadHoa(text, {.state_based = state_based, .max_work = 2'000'000});
    (void)rtlplan::Render(r.diagnostics(), text);
    if (!r.ok()) {
      if (r.diagnostics().empty()) std::abort();
      continue;
    }
    if (r.value().num_states() > 5000) continue;
    const std::string written = ToHoa(r.value());
    const rtlplan::Result<Automaton> again =
        ReadHoa(written, {.state_based = state_based, .max_work = 20'000'000});
    if (!again.ok() || ToHoa(again.value()) != written) {
      std::fprintf(stderr, "hoa_read_fuzzer: round trip failed\n%s", written.c_str());
      std::abort();
    }
  }
  return 0;
}
