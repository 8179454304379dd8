// Nearest-word assignment (common/vlad/nearest_word.h) against a brute-force double evaluation of
// ||f - c||^2, including large-magnitude data where a float GEMM screen alone mis-ranks.
#include "vlad/nearest_word.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>

#include "testing/test_support.h"

namespace vpr {
namespace {

struct Brute {
  std::vector<int32_t> words;
  std::vector<double> distances;
};

// Direct evaluation, strict '<' so ties keep the lower index.
Brute BruteForce(const std::vector<float>& c, int V, int K, const std::vector<float>& f, int n) {
  Brute b;
  for (int i = 0; i < n; ++i) {
    double best = std::numeric_limits<double>::infinity();
    int best_u = -1;
    for (int u = 0; u < V; ++u) {
      double d = 0;
      for (int k = 0; k < K; ++k) {
        const double x = static_cast<double>(f[i * K + k]) - static_cast<double>(c[u * K + k]);
        d += x * x;
      }
      if (d < best) best = d, best_u = u;
    }
    b.words.push_back(best_u);
    b.distances.push_back(best);
  }
  return b;
}

// The float screen alone (||c||^2 - 2 f.c in float): what the refinement exists to correct.
std::vector<int32_t> FloatScreenOnly(const std::vector<float>& c, int V, int K, const std::vector<float>& f, int n) {
  std::vector<int32_t> out;
  for (int i = 0; i < n; ++i) {
    float best = std::numeric_limits<float>::infinity();
    int best_u = 0;
    for (int u = 0; u < V; ++u) {
      float cc = 0, fc = 0;
      for (int k = 0; k < K; ++k) cc += c[u * K + k] * c[u * K + k], fc += f[i * K + k] * c[u * K + k];
      const float d = cc - 2 * fc;
      if (d < best) best = d, best_u = u;
    }
    out.push_back(best_u);
  }
  return out;
}

TEST(NearestWord, SquaredNormsByHand) {
  const float x[] = {3, 4, 0, 1, 2, 2};  // rows (3,4) (0,1) (2,2): 25, 1, 8
  EXPECT_EQ(SquaredNorms(x, 3, 2), (std::vector<double>{25, 1, 8}));
}

TEST(NearestWord, AgreesWithBruteForceOnRandomData) {
  std::mt19937 rng(3);
  std::normal_distribution<float> g(0.f, 1.f);
  for (const auto& [V, K, n] : std::vector<std::tuple<int, int, int>>{{1, 4, 10}, {7, 3, 200}, {64, 32, 500}, {128, 384, 50}}) {
    std::vector<float> c(V * K), f(n * K);
    for (float& x : c) x = g(rng);
    for (float& x : f) x = g(rng);
    std::vector<double> dist;
    const std::vector<int32_t> got = NearestWords(c.data(), SquaredNorms(c.data(), V, K), V, K, f.data(), n, &dist);
    const Brute want = BruteForce(c, V, K, f, n);
    EXPECT_EQ(got, want.words) << "V=" << V << " K=" << K;
    ASSERT_EQ(dist.size(), want.distances.size());
    for (int i = 0; i < n; ++i) EXPECT_DOUBLE_EQ(dist[i], want.distances[i]);
  }
}

TEST(NearestWord, ExactAtLargeMagnitude) {
  // Centroids and features are a common offset of size 1e3..1e5 plus a perturbation of size ~1: ||c||^2 ~ 1e11,
  // so the float product's rounding (~K * 6e-8 * 1e11 ~ 1e5) dwarfs the distance gaps (~1-10).
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> offset(1e3f, 1e5f);
  std::uniform_real_distribution<float> small(-1.f, 1.f);
  const int V = 32, K = 16, n = 400;
  std::vector<float> base(K);
  for (float& b : base) b = offset(rng);
  std::vector<float> c(V * K), f(n * K);
  for (int u = 0; u < V; ++u)
    for (int k = 0; k < K; ++k) c[u * K + k] = base[k] + small(rng);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < K; ++k) f[i * K + k] = base[k] + small(rng);
  const Brute want = BruteForce(c, V, K, f, n);
  // The test is only meaningful if the float screen alone gets some rows wrong.
  const std::vector<int32_t> screen = FloatScreenOnly(c, V, K, f, n);
  int wrong = 0;
  for (int i = 0; i < n; ++i) wrong += screen[i] != want.words[i];
  ASSERT_GT(wrong, n / 4) << "float screen is exact here; make the offset larger";
  std::vector<double> dist;
  const std::vector<int32_t> got = NearestWords(c.data(), SquaredNorms(c.data(), V, K), V, K, f.data(), n, &dist);
  EXPECT_EQ(got, want.words);
  for (int i = 0; i < n; ++i) EXPECT_DOUBLE_EQ(dist[i], want.distances[i]);
}

TEST(NearestWord, TiesGoToLowerIndex) {
  // Small: c0 = (1,0), c1 = (0,1), c2 = (-1,0); f = (0,0) is at 1 from all -> 0; f = (-1,1) is at 5, 1, 1 -> 1.
  const float c[] = {1, 0, 0, 1, -1, 0};
  const float f[] = {0, 0, -1, 1};
  EXPECT_EQ(NearestWords(c, SquaredNorms(c, 3, 2), 3, 2, f, 2), (std::vector<int32_t>{0, 1}));
  // Large: c0 = 10001, c1 = 9999 (both exact floats), f = 10000 is at exactly 1 from each -> 0; the reversed
  // order gives 0 again (the lower index, now 9999).
  const float big[] = {10001.f, 9999.f};
  const float mid[] = {10000.f};
  EXPECT_EQ(NearestWords(big, SquaredNorms(big, 2, 1), 2, 1, mid, 1), (std::vector<int32_t>{0}));
  const float big_rev[] = {9999.f, 10001.f};
  EXPECT_EQ(NearestWords(big_rev, SquaredNorms(big_rev, 2, 1), 2, 1, mid, 1), (std::vector<int32_t>{0}));
  // Exact duplicates at indices 3 and 5 of a large-magnitude vocabulary: always 3.
  std::vector<float> dup = {5e4f, 0, 0, 5e4f, -5e4f, 0, 3e4f, 3e4f, 0, -5e4f, 3e4f, 3e4f};
  const float near_dup[] = {3e4f + 1, 3e4f - 2};
  EXPECT_EQ(NearestWords(dup.data(), SquaredNorms(dup.data(), 6, 2), 6, 2, near_dup, 1), (std::vector<int32_t>{3}));
}

TEST(NearestWord, FeaturesCloseToTheirWordsWithRepeatedRows) {
  // The regime of regional features: non-negative, large norms, each within ~1% of some word, so the
  // float screen's bound (~K * 6e-8 * ||f||^2) admits several candidates per row. 300 rows (more than
  // one product block), a third of them copies of earlier rows, as regions sharing a box give.
  std::mt19937 rng(17);
  std::uniform_real_distribution<float> act(0.f, 40.f), jitter(-0.3f, 0.3f);
  std::uniform_int_distribution<int> word(0, 63), earlier(0, 99);
  const int V = 64, K = 384, n = 300;
  std::vector<float> c(V * K), f(n * K);
  for (float& x : c) x = act(rng);
  for (int i = 0; i < n; ++i) {
    if (i >= 100 && i % 3 == 0) {
      std::copy_n(&f[earlier(rng) * K], K, &f[i * K]);
      continue;
    }
    const int u = word(rng);
    for (int k = 0; k < K; ++k) f[i * K + k] = std::max(0.f, c[u * K + k] + jitter(rng) * 10.f);
  }
  const Brute want = BruteForce(c, V, K, f, n);
  std::vector<double> dist;
  EXPECT_EQ(NearestWords(c.data(), SquaredNorms(c.data(), V, K), V, K, f.data(), n, &dist), want.words);
  for (int i = 0; i < n; ++i) EXPECT_DOUBLE_EQ(dist[i], want.distances[i]) << "row " << i;
  EXPECT_EQ(NearestWords(c.data(), SquaredNorms(c.data(), V, K), V, K, f.data(), n), want.words);
}

TEST(NearestWord, NearTiesAreDecidedByTheInOrderSum) {
  // Every word is a permutation of the same 40 values and every feature a constant vector, so all
  // distances are equal in exact arithmetic; summed in order they differ only by rounding, and the
  // answer must be the word whose in-order double sum is smallest (ties: lower index), as the brute
  // force finds it.
  std::mt19937 rng(19);
  const int V = 12, K = 40, n = 6;
  std::vector<float> base(K);
  for (int k = 0; k < K; ++k) base[k] = 0.1f * static_cast<float>(k + 1);
  std::vector<float> c;
  for (int u = 0; u < V; ++u) {
    std::shuffle(base.begin(), base.end(), rng);
    c.insert(c.end(), base.begin(), base.end());
  }
  std::vector<float> f;
  for (int i = 0; i < n; ++i) f.insert(f.end(), K, 0.37f + 0.61f * static_cast<float>(i));
  const Brute want = BruteForce(c, V, K, f, n);
  std::vector<double> dist;
  EXPECT_EQ(NearestWords(c.data(), SquaredNorms(c.data(), V, K), V, K, f.data(), n, &dist), want.words);
  EXPECT_EQ(NearestWords(c.data(), SquaredNorms(c.data(), V, K), V, K, f.data(), n), want.words);
  for (int i = 0; i < n; ++i) EXPECT_DOUBLE_EQ(dist[i], want.distances[i]);
}

TEST(NearestWord, RefusesNonFiniteRowsNamingTheFirst) {
  const float c[] = {0, 0, 4, 0};
  const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
  const float f[] = {1, 1, 2, 2, 3, inf, 4, 4, nan, 0};
  const std::vector<double> norms = SquaredNorms(c, 2, 2);
  EXPECT_VPR_ERROR(NearestWords(c, norms, 2, 2, f, 5), "feature row 2 holds a non-finite value");
  EXPECT_VPR_ERROR(NearestWords(c, norms, 2, 2, f + 6, 2), "feature row 1 holds a non-finite value");
  EXPECT_EQ(NearestWords(c, norms, 2, 2, f, 2), (std::vector<int32_t>{0, 0}));  // (2,2): 8 vs 8, tie -> 0
}

TEST(NearestWord, EmptyInput) {
  const float c[] = {1, 2};
  std::vector<double> dist = {7};
  EXPECT_TRUE(NearestWords(c, SquaredNorms(c, 1, 2), 1, 2, nullptr, 0, &dist).empty());
  EXPECT_TRUE(dist.empty());
}

}  // namespace
}  // namespace vpr
