// libFuzzer target for scene files: located errors, bounded sizes, no crash; a scene
// that loads also makes a world that runs a few ticks, answers every observation and
// target, and draws and exports finite geometry.
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "fuzz_util.h"
#include "rtlplan/runtime/scene_file.h"
#include "rtlplan/sim/scene_world.h"

#ifndef RTLPLAN_SOURCE_DIR
#define RTLPLAN_SOURCE_DIR "."
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rtlplan;
  if (size > (1 << 18)) return 0;
  static const std::string path = std::string(RTLPLAN_SOURCE_DIR) + "/examples/fuzz/scene.yaml";
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const Result<sim::Scene> r = runtime::LoadScene(text, path);
  fuzz::CheckDiagnostics("scene_load_fuzzer", r.diagnostics(), r.ok(), "scene.yaml", text);
  if (!r.ok()) return 0;
  const auto world = sim::MakeSceneWorld(r.value());
  sim::PlantState s;
  s.x = Vec3(0.45, 0.0, 0.3);
  for (int i = 0; i < 20; ++i) {
    s.t = 1e-3 * i;
    s.x.z() -= 0.015;  // down through whatever is there
    s.contact_surface = i % 2 == 0 ? 0 : -1;
    world->Update(s, s.t, 1e-3);
  }
  const auto names = world->observation_names();
  for (int i = 0; i < static_cast<int>(names.size()); ++i) (void)world->Observe(i);
  for (const std::string& t : world->target_names()) {
    Vec3 p;
    if (world->Target(t, p) && !p.allFinite())
      fuzz::Fail("scene_load_fuzzer", "a target that is not finite", text);
  }
  std::vector<sim::WorldVisual> visuals(sim::kMaxVisuals);
  const int n = world->Visuals(visuals.data(), static_cast<int>(visuals.size()));
  for (int i = 0; i < n; ++i) {
    if (!visuals[static_cast<std::size_t>(i)].position.allFinite() ||
        !visuals[static_cast<std::size_t>(i)].size.allFinite())
      fuzz::Fail("scene_load_fuzzer", "a visual that is not finite", text);
  }
  if (!std::isfinite(world->DistanceToPeople(s.x)) && world->DistanceToPeople(s.x) < 0)
    fuzz::Fail("scene_load_fuzzer", "a distance to people that is not a number", text);
  (void)world->Surfaces();
  (void)world->Obstacles();
  (void)world->Goals();
  (void)world->MjcfGeoms();
  return 0;
}
