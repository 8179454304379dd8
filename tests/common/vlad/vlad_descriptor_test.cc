// Sparse VLAD descriptors (common/vlad/vlad_descriptor.h): dense layout, Score as a dense dot product,
// and Validate's invariants.
#include "vlad/vlad_descriptor.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>

#include "db/reference_database.h"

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

// Random descriptors with `n_words` of V words in use, values N(0, 1/sqrt(K)).
VladDescriptor RandomDescriptor(std::mt19937& rng, int V, int K, int n_words) {
  VladDescriptor d;
  d.V = V;
  d.K = K;
  std::vector<WordId> all(V);
  for (int u = 0; u < V; ++u) all[u] = u;
  std::shuffle(all.begin(), all.end(), rng);
  d.words.assign(all.begin(), all.begin() + n_words);
  std::sort(d.words.begin(), d.words.end());
  std::normal_distribution<float> g(0.f, 1.f / std::sqrt(static_cast<float>(K)));
  for (int i = 0; i < n_words * K; ++i) d.values.push_back(g(rng));
  return d;
}

TEST(VladDescriptor, ScoreOfRegionVladShapesEqualsDenseDot) {
  // K = 384 (12 full lane blocks), 40 (one block and a tail), 7 (tail only); ~50 of 256 words used.
  std::mt19937 rng(37);
  for (int K : {384, 40, 7}) {
    for (int trial = 0; trial < 10; ++trial) {
      const VladDescriptor a = RandomDescriptor(rng, 256, K, 50), b = RandomDescriptor(rng, 256, K, 50);
      const std::vector<float> x = a.ToDense(), y = b.ToDense();
      double dot = 0, scale = 0;
      for (size_t i = 0; i < x.size(); ++i) dot += static_cast<double>(x[i]) * y[i], scale += std::fabs(x[i] * y[i]);
      EXPECT_NEAR(Score(a, b), dot, 2e-6 * scale + 1e-7) << "K=" << K;
      EXPECT_EQ(Score(a, b), Score(b, a)) << "K=" << K;
    }
  }
}

TEST(VladDescriptor, ScoreEqualsTheDatabasesFp32ScoreBitForBit) {
  // The offline evaluation ranks with Score, the matcher with the database: the same float for the same
  // pair, so that vpr eval and the services agree to the last bit (docs/scoring.md).
  std::mt19937 rng(41);
  for (int K : {384, 40}) {
    DatabaseOptions options;
    options.vocabulary_id = "score-test";
    options.V = 256;
    options.K = K;
    options.threads = 1;
    const std::unique_ptr<ReferenceDatabase> db = CreateDatabase(options);
    std::vector<VladDescriptor> refs;
    for (int i = 0; i < 30; ++i) {
      refs.push_back(RandomDescriptor(rng, 256, K, 20 + i % 40));
      ReferenceInfo info;
      info.source = "s";
      info.frame = i;
      db->Add(info, refs.back());
    }
    for (int q = 0; q < 5; ++q) {
      const VladDescriptor query = RandomDescriptor(rng, 256, K, 51);
      SearchParams params;
      params.k = 30;
      for (const Match& m : db->Search(query, params))
        EXPECT_EQ(m.score, Score(query, refs[m.id - 1])) << "K=" << K << " reference " << m.id;
    }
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
