#pragma once
// The motion patterns of the example recipe files (examples/*/demos.yaml), for the
// tests that learn from their demos.
#include <gtest/gtest.h>

#include <string_view>
#include <vector>

#include "rtlplan/learn/demo_recipe.h"
#include "rtlplan/learn/synthetic.h"
#include "rtlplan/testing/testing.h"

namespace rtlplan::learn::test {

inline constexpr const char* kExampleRecipes[] = {"examples/whiteboard/demos.yaml",
                                                  "examples/mannequin/demos.yaml"};

// Every motion of both files, in their order; a test failure if one does not load.
inline std::vector<MotionPattern> ExamplePatterns() {
  std::vector<MotionPattern> all;
  for (const char* file : kExampleRecipes) {
    auto r = LoadDemoRecipesFile((testing::SourceDir() / file).string());
    EXPECT_TRUE(r.ok()) << RenderFromFiles(r.diagnostics());
    if (!r.ok()) continue;
    for (MotionPattern& m : std::move(r).value()) all.push_back(std::move(m));
  }
  return all;
}

// The example motion called `name`; a test failure (and an empty pattern) if none is.
inline MotionPattern ExamplePattern(std::string_view name) {
  for (MotionPattern& m : ExamplePatterns()) {
    if (m.name == name) return std::move(m);
  }
  ADD_FAILURE() << "no example motion '" << name << "'";
  return {};
}

// One `wipe_right` demo recorded as real ones are: its end `gap` m from its start along x
// (the authors' second wiping_right demo ends 3.1 cm from it), drifting there linearly.
inline std::vector<ds::Demonstration> GappedWipeRight(double gap) {
  std::vector<ds::Demonstration> demos = GenerateDemonstrations(ExamplePattern("wipe_right"), 1, 3);
  ds::Demonstration& d = demos.front();
  const std::size_t n = d.position.size();
  for (std::size_t i = 0; i < n; ++i)
    d.position[i].x() += gap * static_cast<double>(i) / static_cast<double>(n - 1);
  return demos;
}

}  // namespace rtlplan::learn::test
