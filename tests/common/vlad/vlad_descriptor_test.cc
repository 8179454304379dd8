// Sparse VLAD descriptors (common/vlad/vlad_descriptor.h): dense layout, Score as a dense dot product,
// and Validate's invariants.
#include "vlad/vlad_descriptor.h"

#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "testing/test_support.h"

namespace vpr {
namespace {

VladDescriptor Make(int V, int K, std::vector<WordId> words, std::vector<float> values) {
  VladDescriptor d;
  d.V = V;
  d.K = K;
  d.words = std::move(words);
  d.values = std::move(values);
  return d;
}

TEST(VladDescriptor, ToDenseIsWordMajor) {
  // V = 4, K = 2, words 0 and 2: dense = [1 2 | 0 0 | 3 4 | 0 0].
  const VladDescriptor a = Make(4, 2, {0, 2}, {1, 2, 3, 4});
  EXPECT_EQ(a.ToDense(), (std::vector<float>{1, 2, 0, 0, 3, 4, 0, 0}));
  EXPECT_EQ(Make(2, 3, {}, {}).ToDense(), std::vector<float>(6, 0.f));
}

TEST(VladDescriptor, ScoreByHand) {
  // a: word 0 (1,2), word 2 (3,4); b: word 1 (5,6), word 2 (7,8), word 3 (9,10).
  // Only word 2 is shared: 3*7 + 4*8 = 21 + 32 = 53.
  const VladDescriptor a = Make(4, 2, {0, 2}, {1, 2, 3, 4});
  const VladDescriptor b = Make(4, 2, {1, 2, 3}, {5, 6, 7, 8, 9, 10});
  EXPECT_EQ(Score(a, b), 53.f);
  EXPECT_EQ(Score(b, a), 53.f);
  // Self: 1+4+9+16 = 30; 25+36+49+64+81+100 = 355.
  EXPECT_EQ(Score(a, a), 30.f);
  EXPECT_EQ(Score(b, b), 355.f);
  // Disjoint words: 0.
  EXPECT_EQ(Score(a, Make(4, 2, {1, 3}, {1, 1, 1, 1})), 0.f);
}

TEST(VladDescriptor, ScoreEqualsDenseDotOnRandomDescriptors) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> val(-1.f, 1.f);
  std::bernoulli_distribution used(0.3);
  const int V = 50, K = 7;
  for (int trial = 0; trial < 50; ++trial) {
    VladDescriptor d[2];
    for (auto& x : d) {
      x.V = V;
      x.K = K;
      for (int u = 0; u < V; ++u)
        if (used(rng)) {
          x.words.push_back(u);
          for (int k = 0; k < K; ++k) x.values.push_back(val(rng));
        }
      ASSERT_NO_THROW(x.Validate());
    }
    const std::vector<float> a = d[0].ToDense(), b = d[1].ToDense();
    double dot = 0;
    for (size_t i = 0; i < a.size(); ++i) dot += static_cast<double>(a[i]) * b[i];
    EXPECT_NEAR(Score(d[0], d[1]), dot, 1e-5) << "trial " << trial;
  }
}

TEST(VladDescriptor, ScoreRejectsShapeMismatch) {
  const VladDescriptor a = Make(4, 2, {0}, {1, 2});
  EXPECT_VPR_ERROR(Score(a, Make(5, 2, {0}, {1, 2})), "V=4", "V=5");
  EXPECT_VPR_ERROR(Score(a, Make(4, 1, {0}, {1})), "K=2", "K=1");
}

TEST(VladDescriptor, ValidateAcceptsGoodDescriptors) {
  EXPECT_NO_THROW(Make(4, 2, {0, 2, 3}, {1, 2, 3, 4, 5, 6}).Validate());
  EXPECT_NO_THROW(Make(4, 2, {}, {}).Validate());
}

TEST(VladDescriptor, ValidateRejectsBrokenInvariants) {
  EXPECT_VPR_ERROR(Make(4, 2, {2, 0}, {1, 2, 3, 4}).Validate(), "ascending");
  EXPECT_VPR_ERROR(Make(4, 2, {1, 1}, {1, 2, 3, 4}).Validate(), "ascending");
  EXPECT_VPR_ERROR(Make(4, 2, {0, 4}, {1, 2, 3, 4}).Validate(), "word id 4", "out of range");
  EXPECT_VPR_ERROR(Make(4, 2, {-1, 2}, {1, 2, 3, 4}).Validate(), "word id -1");
  EXPECT_VPR_ERROR(Make(4, 2, {0, 2}, {1, 2, 3}).Validate(), "3 values", "expected 4");
  EXPECT_VPR_ERROR(Make(4, 2, {0}, {1, 2, 3}).Validate(), "expected 2");
  EXPECT_VPR_ERROR(Make(4, 2, {0}, {1, std::numeric_limits<float>::quiet_NaN()}).Validate(), "non-finite", "index 1");
  EXPECT_VPR_ERROR(Make(4, 2, {0}, {std::numeric_limits<float>::infinity(), 0}).Validate(), "non-finite");
  EXPECT_VPR_ERROR(Make(0, 2, {}, {}).Validate(), "V and K");
  EXPECT_VPR_ERROR(Make(4, 0, {}, {}).Validate(), "V and K");
}

}  // namespace
}  // namespace vpr
