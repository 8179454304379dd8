// "Did you mean" (common/util/closest_name.h): distances by hand, and which names count as close.
#include "util/closest_name.h"

#include <gtest/gtest.h>

namespace vpr {
namespace {

TEST(EditDistance, CountsEachEditOnce) {
  EXPECT_EQ(EditDistance("", ""), 0u);
  EXPECT_EQ(EditDistance("abc", ""), 3u);
  EXPECT_EQ(EditDistance("", "ab"), 2u);
  EXPECT_EQ(EditDistance("--half-precison", "--half-precision"), 1u);  // one insertion
  EXPECT_EQ(EditDistance("--exit-when-don", "--exit-when-done"), 1u);
  EXPECT_EQ(EditDistance("--tpo-k", "--top-k"), 1u);  // neighbours swapped
  EXPECT_EQ(EditDistance("kitten", "sitting"), 3u);   // s/k, s/e->i, +g
  EXPECT_EQ(EditDistance("ca", "abc"), 3u);           // optimal string alignment: a swap is not edited again
}

TEST(ClosestName, NearEnoughOnly) {
  const std::vector<std::string> flags = {"--half-precision", "--help", "--domain", "--top-k", "--workers"};
  EXPECT_EQ(ClosestName("--half-precison", flags), "--half-precision");
  EXPECT_EQ(ClosestName("--worker", flags), "--workers");
  EXPECT_EQ(ClosestName("--domian", flags), "--domain");
  EXPECT_EQ(ClosestName("--k", flags), "");  // distance 4 to --top-k: not a typo of it
  EXPECT_EQ(ClosestName("--verbose", flags), "");
  EXPECT_EQ(ClosestName("staus", {"status", "save", "query"}), "status");
  EXPECT_EQ(ClosestName("x", {}), "");
}

}  // namespace
}  // namespace vpr
