// "Did you mean": the nearest name within a typo's distance, none beyond it.
#include "rtlplan/core/suggest.h"

#include <gtest/gtest.h>

namespace rtlplan {
namespace {

TEST(Suggest, EditDistanceCountsInsertionsDeletionsSubstitutionsAndSwaps) {
  EXPECT_EQ(EditDistance("duration", "duration"), 0);
  EXPECT_EQ(EditDistance("durration", "duration"), 1);  // an insertion
  EXPECT_EQ(EditDistance("duraton", "duration"), 1);    // a deletion
  EXPECT_EQ(EditDistance("duratiom", "duration"), 1);   // a substitution
  EXPECT_EQ(EditDistance("durtaion", "duration"), 1);   // neighbours swapped
  EXPECT_EQ(EditDistance("Seed", "seed"), 0);           // case does not count
  EXPECT_EQ(EditDistance("", "abc"), 3);
  EXPECT_EQ(EditDistance("abcdefgh", "zzzzzzzz", 3), 4);  // stops above the limit
}

TEST(Suggest, TheNearestNameWithinATyposReach) {
  const std::vector<std::string> verbs = {"ltl",   "translate", "hoa",   "check", "plan", "run",
                                          "serve", "learn",     "demos", "model", "sweep"};
  EXPECT_EQ(NearestName("runn", verbs), "run");
  EXPECT_EQ(NearestName("trnaslate", verbs), "translate");
  EXPECT_EQ(NearestName("swep", verbs), "sweep");
  EXPECT_EQ(NearestName("xyzzy", verbs), "");
  EXPECT_EQ(NearestName("run", verbs), "");  // the word itself is no suggestion
  EXPECT_EQ(DidYouMean("pussh", {"push", "stain"}), "; did you mean 'push'?");
  EXPECT_EQ(DidYouMean("q", {"push", "stain"}), "");
}

}  // namespace
}  // namespace rtlplan
