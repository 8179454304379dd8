// The vocabulary (common/vlad/vocabulary.h): construction checks, nearest-word assignment, and the
// compatibility check that keeps a vocabulary from being applied to other features.
#include "vlad/vocabulary.h"

#include <gtest/gtest.h>

#include <limits>

#include "testing/test_support.h"

namespace vpr {
namespace {

const VocabularyInfo kInfo{"squeezenet1.1_places365", "fire6/concat", 200, 1.0f};

TEST(Vocabulary, HoldsWhatItWasGiven) {
  const Vocabulary v(kInfo, 2, 3, {1, 2, 3, 4, 5, 6});
  EXPECT_EQ(v.V(), 2);
  EXPECT_EQ(v.K(), 3);
  EXPECT_EQ(v.info(), kInfo);
  EXPECT_EQ(v.word(1)[0], 4.f);
  EXPECT_EQ(v.word(1)[2], 6.f);
  EXPECT_TRUE(v.id().empty());  // never serialised
}

TEST(Vocabulary, RejectsBadConstruction) {
  EXPECT_VPR_ERROR(Vocabulary(kInfo, 2, 3, {1, 2, 3, 4, 5}), "5 centroid values", "V=2", "K=3");
  EXPECT_VPR_ERROR(Vocabulary(kInfo, 0, 3, {}), "positive");
  EXPECT_VPR_ERROR(Vocabulary(kInfo, 1, 0, {}), "positive");
  EXPECT_VPR_ERROR(Vocabulary(kInfo, 1, 2, {0, std::numeric_limits<float>::quiet_NaN()}), "non-finite");
  EXPECT_VPR_ERROR(Vocabulary(kInfo, 1, 2, {std::numeric_limits<float>::infinity(), 0}), "non-finite");
}

TEST(Vocabulary, AssignNearestWithTiesToLowerIndex) {
  // c0 = (1,0), c1 = (0,1), c2 = (-1,0), c3 = (0,1) (a duplicate of c1).
  //   (0,0):  1, 1, 1, 1 -> 0 (four-way tie)
  //   (-1,1): 4+1=5, 1+0=1, 0+1=1, 1 -> 1 (tie 1/2/3)
  //   (-2,0): 9, 4+1=5, 1, 5 -> 2
  //   (0,3):  1+9=10, 4, 1+9=10, 4 -> 1 (tie with the duplicate 3)
  //   (3,0):  4, 9+1=10, 16, 10 -> 0
  const Vocabulary v(kInfo, 4, 2, {1, 0, 0, 1, -1, 0, 0, 1});
  const float f[] = {0, 0, -1, 1, -2, 0, 0, 3, 3, 0};
  EXPECT_EQ(v.Assign(f, 5), (std::vector<int32_t>{0, 1, 2, 1, 0}));
  EXPECT_TRUE(v.Assign(f, 0).empty());
}

TEST(Vocabulary, CompatibleWithItsOwnSettings) {
  const Vocabulary v(kInfo, 2, 3, {1, 2, 3, 4, 5, 6});
  EXPECT_NO_THROW(v.CheckCompatible(kInfo, 3));
}

TEST(Vocabulary, CheckCompatibleNamesBothSides) {
  Vocabulary v(kInfo, 2, 3, {1, 2, 3, 4, 5, 6});
  v.set_id("0badf00d");
  VocabularyInfo other = kInfo;
  other.model_id = "mobilenet_v2_1.0_224";
  EXPECT_VPR_ERROR(v.CheckCompatible(other, 3), "0badf00d", "squeezenet1.1_places365", "mobilenet_v2_1.0_224");
  other = kInfo;
  other.blob = "fire7/concat";
  EXPECT_VPR_ERROR(v.CheckCompatible(other, 3), "fire6/concat", "fire7/concat");
  other = kInfo;
  other.top_n = 400;
  EXPECT_VPR_ERROR(v.CheckCompatible(other, 3), "N=200", "N=400");
  other = kInfo;
  other.step = 0.5f;
  EXPECT_VPR_ERROR(v.CheckCompatible(other, 3), "q=1", "q=0.5");
  EXPECT_VPR_ERROR(v.CheckCompatible(kInfo, 384), "K=3", "K=384");
}

TEST(Vocabulary, InfoToStringAndEquality) {
  EXPECT_EQ(kInfo.ToString(), "model 'squeezenet1.1_places365', blob 'fire6/concat', N=200, q=1");
  VocabularyInfo same = kInfo;
  EXPECT_TRUE(same == kInfo);
  same.step = 1.5f;
  EXPECT_FALSE(same == kInfo);
}

}  // namespace
}  // namespace vpr
