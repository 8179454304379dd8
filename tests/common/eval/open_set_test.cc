// Open-set counting (common/eval/open_set.h) on a hand example.
#include "eval/open_set.h"

#include <gtest/gtest.h>

#include <limits>

#include "testing/test_support.h"

namespace vpr {
namespace {

TEST(OpenSet, ParsesTheRange) {
  OpenSetRange r = ParseOpenSetRange("", 200);
  EXPECT_EQ(r.first, 100);
  EXPECT_EQ(r.last, 200);
  r = ParseOpenSetRange("true", 7);  // the flag without a value
  EXPECT_EQ(r.first, 3);
  EXPECT_EQ(r.last, 7);
  r = ParseOpenSetRange("10:20", 200);
  EXPECT_EQ(r.first, 10);
  EXPECT_EQ(r.last, 20);
  EXPECT_VPR_ERROR(ParseOpenSetRange("20:10", 200), "20:10", "0 <= A < B <= 200");
  EXPECT_VPR_ERROR(ParseOpenSetRange("0:201", 200), "0:201");
  EXPECT_VPR_ERROR(ParseOpenSetRange("0:200", 200), "leaves no reference");
  EXPECT_VPR_ERROR(ParseOpenSetRange("a:b", 200), "'a:b'", "expected A:B");
  EXPECT_VPR_ERROR(ParseOpenSetRange("5", 200), "'5'", "expected A:B");
  EXPECT_VPR_ERROR(ParseOpenSetRange("5:6x", 200), "'5:6x'");
  EXPECT_EQ(KeptReferences({1, 3}, 5), (std::vector<bool>{true, false, false, true, true}));
}

TEST(OpenSet, CountsUnknownQueriesDeclaredKnown) {
  // Six queries, query q's correct reference is q; references 3..5 are left out, so queries 3, 4, 5
  // are unknown. Threshold 0.25 (calibrated on the closed set).
  const GroundTruth gt = GroundTruth::FromTolerance(6, 6, 0);
  const std::vector<bool> kept = KeptReferences({3, 6}, 6);
  DecisionSamples open{"margin", {{0}, {1}, {0}, {2}, {1}, {0}}, {0.5, 0.1, 0.3, 0.4, 0.05, 0.2}};
  DecisionMetrics closed;
  closed.name = "margin";
  closed.operating_point.threshold = 0.25;
  const std::vector<OpenSetCounts> c = CountOpenSet({open}, {closed}, gt, kept);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].name, "margin");
  EXPECT_EQ(c[0].threshold, 0.25);
  EXPECT_EQ(c[0].unknown_queries, 3);
  EXPECT_EQ(c[0].declared_known, 1);  // query 3 (0.4); 4 (0.05) and 5 (0.2) stay below
  EXPECT_EQ(c[0].known_queries, 3);
  EXPECT_EQ(c[0].known_accepted, 2);          // queries 0 (0.5) and 2 (0.3)
  EXPECT_EQ(c[0].known_accepted_correct, 1);  // query 2 chose reference 0
  // A threshold of +inf (precision not reachable) declares nothing known.
  closed.operating_point.threshold = std::numeric_limits<double>::infinity();
  EXPECT_EQ(CountOpenSet({open}, {closed}, gt, kept)[0].declared_known, 0);
  closed.name = "cosine";
  EXPECT_VPR_ERROR(CountOpenSet({open}, {closed}, gt, kept), "no closed-set threshold", "margin");
}

}  // namespace
}  // namespace vpr
