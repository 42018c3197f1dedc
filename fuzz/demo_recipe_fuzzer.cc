// libFuzzer target for demo recipe files: located errors, bounded numbers, no crash;
// a recipe that loads also makes one short demo of each of its motions, every sample
// finite (the generator accepts whatever the loader accepted).
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz_util.h"
#include "rtlplan/learn/demo_recipe.h"
#include "rtlplan/learn/synthetic.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rtlplan;
  if (size > (1 << 18)) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const Result<std::vector<learn::MotionPattern>> r = learn::LoadDemoRecipes(text, "demos.yaml");
  fuzz::CheckDiagnostics("demo_recipe_fuzzer", r.diagnostics(), r.ok(), "demos.yaml", text);
  if (!r.ok()) return 0;
  if (r.value().empty() || r.value().size() > learn::kMaxRecipeMotions)
    fuzz::Fail("demo_recipe_fuzzer", "a recipe with no motions or too many", text);
  for (const learn::MotionPattern& m : r.value()) {
    const auto demos = learn::GenerateDemonstrations(m, 1, 1, 20);
    if (demos.size() != 1 || demos[0].position.size() != 20)
      fuzz::Fail("demo_recipe_fuzzer", "a demo of the wrong size", text);
    if (!(demos[0].duration > 0) || !std::isfinite(demos[0].duration))
      fuzz::Fail("demo_recipe_fuzzer", "a demo duration that is not finite and positive", text);
    for (const Vec3& p : demos[0].position) {
      if (!p.allFinite()) fuzz::Fail("demo_recipe_fuzzer", "a demo sample that is not finite", text);
    }
  }
  return 0;
}
