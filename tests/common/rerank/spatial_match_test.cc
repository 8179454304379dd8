// Mutual nearest-neighbour region matches and their spatial consensus (common/rerank/spatial_match.h),
// on signatures built by hand: codes with chosen bits set, so every distance is counted by hand.
#include "rerank/spatial_match.h"

#include <gtest/gtest.h>

#include "rerank/region_code.h"
#include "testing/hand_signature.h"
#include "testing/test_support.h"

namespace vpr {
namespace {

using testing::HandQuery;
using testing::HandReference;


TEST(SpatialMatch, MutualNearestNeighboursOfTheHandExample) {
  const std::vector<RegionPair> pairs = MutualNearestNeighbours(HandQuery(), HandReference());
  const std::vector<RegionPair> expected = {{0, 0}, {1, 1}, {2, 2}, {3, 3}, {4, 4}};  // q5 -> r0 is not mutual
  EXPECT_EQ(pairs, expected);
}

TEST(SpatialMatch, ConsensusAndInliersByTolerance) {
  // Tolerance 1: the displacement (0, 2) of pair 0 is agreed with by pairs 0, 1, 2 (0.5 and 0.5 off)
  // and 3 (0.5 and 1 off): 4. Pair 2's (0.5, 2.5) gets 3 (pair 3 is 1.5 off in columns), pair 3's
  // 3 as well (pair 2 too far), pair 4 only itself. Pairs 0 and 1 tie with 4: the earlier wins.
  SpatialMatch m = VerifySpatially(HandQuery(), HandReference(), 1.0f);
  EXPECT_EQ(m.matches, 5);
  EXPECT_EQ(m.inliers, 4);
  EXPECT_EQ(m.shift_rows, 0.0f);
  EXPECT_EQ(m.shift_cols, 2.0f);
  const std::vector<RegionPair> four = {{0, 0}, {1, 1}, {2, 2}, {3, 3}};
  EXPECT_EQ(m.inlier_pairs, four);
  // Tolerance 0.5: (0, 2) keeps 0, 1 and 2 (pair 3 is 1 off in columns): 3.
  m = VerifySpatially(HandQuery(), HandReference(), 0.5f);
  EXPECT_EQ(m.inliers, 3);
  const std::vector<RegionPair> three = {{0, 0}, {1, 1}, {2, 2}};
  EXPECT_EQ(m.inlier_pairs, three);
  // Tolerance 0: only equal displacements, pairs 0 and 1.
  EXPECT_EQ(VerifySpatially(HandQuery(), HandReference(), 0.0f).inliers, 2);
  // Tolerance 6: pair 4 is 5.5 / 7.5 off pair 0, 6 / 8 off pair 2, 6 / 6.5 off pair 3: still 4.
  m = VerifySpatially(HandQuery(), HandReference(), 6.0f);
  EXPECT_EQ(m.inliers, 4);
  EXPECT_EQ(m.shift_cols, 2.0f);
  // Tolerance 6.5: pair 3's displacement (0.5, 1) now reaches pair 4 and the other three: the
  // consensus moves to pair 3, with all 5.
  m = VerifySpatially(HandQuery(), HandReference(), 6.5f);
  EXPECT_EQ(m.inliers, 5);
  EXPECT_EQ(m.shift_rows, 0.5f);
  EXPECT_EQ(m.shift_cols, 1.0f);
}

TEST(SpatialMatch, EmptyAndForeignSignatures) {
  const RegionSignature empty;
  EXPECT_TRUE(MutualNearestNeighbours(empty, HandReference()).empty());
  const SpatialMatch m = VerifySpatially(HandQuery(), empty, 1.0f);
  EXPECT_EQ(m.matches, 0);
  EXPECT_EQ(m.inliers, 0);
  RegionSignature other;
  other.count = 1;
  other.code_bytes = 8;
  other.boxes = {0, 1, 0, 1};
  other.codes.assign(8, 0);
  EXPECT_VPR_ERROR(MutualNearestNeighbours(HandQuery(), other), "8 bytes", "another region code");
  EXPECT_VPR_ERROR(VerifySpatially(HandQuery(), HandReference(), -1.0f), "tolerance", "-1");
}

TEST(SpatialMatch, EveryRegionMatchesItself) {
  // A signature against itself: all regions with distinct codes are mutual with themselves, and
  // every displacement is 0. q0 and q5 differ (2 bits), so all six match.
  const SpatialMatch m = VerifySpatially(HandQuery(), HandQuery(), 0.0f);
  EXPECT_EQ(m.matches, 6);
  EXPECT_EQ(m.inliers, 6);
}

}  // namespace
}  // namespace vpr
