// The margin (common/decision/margin.h): neighbourhoods within one source, other sources always outside.
#include "decision/margin.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "testing/test_support.h"

namespace vpr {
namespace {

Candidate C(uint64_t id, const std::string& source, int64_t frame, float score) {
  return {id, source, frame, score, score, -1};
}

std::vector<Candidate> Example() {
  return {C(1, "robot1", 10, 0.9f), C(2, "robot1", 12, 0.85f), C(3, "robot1", 13, 0.8f),
          C(4, "robot1", 14, 0.7f), C(5, "robot2", 11, 0.6f),  C(6, "robot1", 5, 0.75f)};
}

float MarginOf(const std::vector<Candidate>& c, int window) { return Margin(c, MarginOptions{window}); }

TEST(Margin, RunnerUpOutsideTheNeighbourhood) {
  // Best robot1/10 (0.9). W = 3: robot1 frames 7..13 are its neighbourhood (0.85, 0.8 left aside);
  // outside: robot1/14 0.7, robot1/5 0.75, robot2/11 0.6 (same frame number, other source) -> 0.75.
  EXPECT_FLOAT_EQ(MarginOf(Example(), 3), 0.9f - 0.75f);
  // W = 5: robot1/5 and /14 join the neighbourhood; robot2/11 is still outside -> 0.6.
  EXPECT_FLOAT_EQ(MarginOf(Example(), 5), 0.9f - 0.6f);
  // W = 0: only the best itself -> 0.85.
  EXPECT_FLOAT_EQ(MarginOf(Example(), 0), 0.9f - 0.85f);
  // W = 1000: robot2 only.
  EXPECT_FLOAT_EQ(MarginOf(Example(), 1000), 0.9f - 0.6f);
}

TEST(Margin, ListOrderDoesNotMatter) {
  std::vector<Candidate> c = Example();
  std::reverse(c.begin(), c.end());
  EXPECT_FLOAT_EQ(MarginOf(c, 3), 0.9f - 0.75f);
}

TEST(Margin, BestByFinalScoreThenCosineThenId) {
  // Equal final scores: the higher cosine is the best (robot1/50, cosine 0.5), so robot1/10 is the
  // runner-up outside: margin 0.
  std::vector<Candidate> c = {{7, "robot1", 10, 0.4f, 0.8f, 3}, {8, "robot1", 50, 0.5f, 0.8f, 2}};
  EXPECT_FLOAT_EQ(MarginOf(c, 3), 0.f);
  EXPECT_TRUE(InNeighbourhood("robot1", 50, "robot1", 47, 3));
  EXPECT_FALSE(InNeighbourhood("robot1", 50, "robot1", 46, 3));
  EXPECT_FALSE(InNeighbourhood("robot1", 50, "robot2", 50, 3));
}

TEST(Margin, NothingOutsideCountsAsZero) {
  EXPECT_FLOAT_EQ(MarginOf({C(1, "a", 10, 0.9f), C(2, "a", 11, 0.5f)}, 3), 0.9f);
  EXPECT_FLOAT_EQ(MarginOf({C(1, "a", 10, -0.2f)}, 3), -0.2f);
  EXPECT_EQ(MarginOf({}, 3), 0.f);
  EXPECT_VPR_ERROR(MarginOf(Example(), -1), "window", "-1");
}

}  // namespace
}  // namespace vpr
