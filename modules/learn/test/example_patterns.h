#pragma once
// The motion patterns of the example recipe files (examples/*/demos.yaml), for the
// tests that learn from their demos.
#include <gtest/gtest.h>

#include <string_view>
#include <vector>

#include "rtlplan/learn/demo_recipe.h"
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

}  // namespace rtlplan::learn::test
