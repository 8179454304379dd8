// k-means (common/vlad/kmeans.h): recovery of well-separated clusters, determinism, input checks.
#include "vlad/kmeans.h"

#include <gtest/gtest.h>
#include <opencv2/core/utility.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "testing/test_support.h"

namespace vpr {
namespace {

constexpr int kK = 3;
// Four centres 100 apart; points within +-1 of them, so the clusters cannot be confused.
const float kCentres[4][kK] = {{0, 0, 0}, {100, 0, 0}, {0, 100, 0}, {0, 0, 100}};

struct Data {
  std::vector<float> points;  // n x kK
  std::vector<int> truth;     // centre of each point
};

// `per` points per centre, interleaved (point i belongs to centre i % 4).
Data Clusters(int per, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> noise(-1.f, 1.f);
  Data d;
  for (int i = 0; i < 4 * per; ++i) {
    const int t = i % 4;
    for (int k = 0; k < kK; ++k) d.points.push_back(kCentres[t][k] + noise(rng));
    d.truth.push_back(t);
  }
  return d;
}

KMeansOptions Options(int V, uint64_t seed = 20190101) {
  KMeansOptions o;
  o.clusters = V;
  o.seed = seed;
  return o;
}

TEST(KMeans, RecoversSeparatedClusters) {
  const Data d = Clusters(50, 1);
  const int n = static_cast<int>(d.truth.size());
  const KMeansResult r = KMeans(d.points.data(), n, kK, Options(4));
  ASSERT_EQ(r.centroids.size(), 4u * kK);
  EXPECT_TRUE(r.converged);
  // The true cluster means, computed directly.
  double mean[4][kK] = {};
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < kK; ++k) mean[d.truth[i]][k] += d.points[i * kK + k] / 50.0;
  // Each centroid is one cluster's mean (one-to-one), to float precision.
  std::vector<bool> used(4, false);
  for (int u = 0; u < 4; ++u) {
    int match = -1;
    for (int t = 0; t < 4; ++t) {
      double d2 = 0;
      for (int k = 0; k < kK; ++k) d2 += (r.centroids[u * kK + k] - mean[t][k]) * (r.centroids[u * kK + k] - mean[t][k]);
      if (d2 < 1e-6) match = t;
    }
    ASSERT_GE(match, 0) << "centroid " << u << " is no cluster mean";
    EXPECT_FALSE(used[match]) << "two centroids on cluster " << match;
    used[match] = true;
  }
  // Inertia: the sum of squared distances of each point to its cluster's mean.
  double inertia = 0;
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < kK; ++k) {
      const double x = d.points[i * kK + k] - mean[d.truth[i]][k];
      inertia += x * x;
    }
  EXPECT_NEAR(r.inertia, inertia, 1e-3 * inertia);
}

TEST(KMeans, SameSeedSameCentroids) {
  const Data d = Clusters(40, 2);
  const int n = static_cast<int>(d.truth.size());
  const KMeansResult a = KMeans(d.points.data(), n, kK, Options(6, 99));
  const KMeansResult b = KMeans(d.points.data(), n, kK, Options(6, 99));
  EXPECT_EQ(a.centroids, b.centroids);  // bit-identical
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.inertia, b.inertia);
}

TEST(KMeans, IndependentOfThreadCount) {
  // Enough points for several 1024-row assignment chunks.
  const Data d = Clusters(800, 3);
  const int n = static_cast<int>(d.truth.size());
  const int threads = cv::getNumThreads();
  cv::setNumThreads(1);
  const KMeansResult one = KMeans(d.points.data(), n, kK, Options(5));
  cv::setNumThreads(std::max(2, threads));
  const KMeansResult many = KMeans(d.points.data(), n, kK, Options(5));
  cv::setNumThreads(threads);
  EXPECT_EQ(one.centroids, many.centroids);
}

TEST(KMeans, IterationCallback) {
  const Data d = Clusters(20, 4);
  std::vector<std::pair<int, int>> calls;
  const KMeansResult r = KMeans(d.points.data(), 80, kK, Options(4),
                                [&](int it, int changed) { calls.emplace_back(it, changed); });
  ASSERT_EQ(static_cast<int>(calls.size()), r.iterations);
  for (size_t i = 0; i < calls.size(); ++i) EXPECT_EQ(calls[i].first, static_cast<int>(i) + 1);
  EXPECT_EQ(calls.front().second, 80);  // the first iteration assigns every point
  ASSERT_TRUE(r.converged);
  EXPECT_EQ(calls.back().second, 0);
}

TEST(KMeans, ZeroIterationsKeepsSeedsThatAreDataPoints) {
  const Data d = Clusters(10, 5);
  KMeansOptions o = Options(4);
  o.max_iterations = 0;
  const KMeansResult r = KMeans(d.points.data(), 40, kK, o);
  EXPECT_EQ(r.iterations, 0);
  for (int u = 0; u < 4; ++u) {
    bool found = false;
    for (int i = 0; i < 40 && !found; ++i)
      found = std::equal(d.points.begin() + i * kK, d.points.begin() + (i + 1) * kK, r.centroids.begin() + u * kK);
    EXPECT_TRUE(found) << "seed " << u << " is not a data point";
  }
}

TEST(KMeans, AsManyPointsAsWords) {
  // n == V: every point becomes its own word, inertia 0.
  const float p[] = {0, 0, 0, 5, 5, 5, -3, 2, 1};
  const KMeansResult r = KMeans(p, 3, 3, Options(3));
  EXPECT_EQ(r.inertia, 0.0);
  std::vector<std::vector<float>> got, want = {{0, 0, 0}, {5, 5, 5}, {-3, 2, 1}};
  for (int u = 0; u < 3; ++u) got.emplace_back(r.centroids.begin() + u * 3, r.centroids.begin() + (u + 1) * 3);
  std::sort(got.begin(), got.end());
  std::sort(want.begin(), want.end());
  EXPECT_EQ(got, want);
}

TEST(KMeans, DuplicatePointsStillGiveVWords) {
  // 6 identical points and 2 others, V = 4: at most 3 distinct centroids exist; the call must still return
  // 4 finite centroids without error.
  std::vector<float> p(8 * 2, 1.f);
  p[12] = 9, p[13] = 9, p[14] = -9, p[15] = 4;
  const KMeansResult r = KMeans(p.data(), 8, 2, Options(4));
  ASSERT_EQ(r.centroids.size(), 8u);
  for (float x : r.centroids) EXPECT_TRUE(std::isfinite(x));
  EXPECT_NEAR(r.inertia, 0.0, 1e-9);
}

TEST(KMeans, RejectsNonFinitePoints) {
  // A NaN point gets word -1 from NearestWords; k-means then accumulates it at sum[-K] (out of bounds) and
  // returns a NaN centroid. Expected: vpr::Error before any iteration.
  const float p[] = {0, 0, 1, 1, std::numeric_limits<float>::quiet_NaN(), 0, 5, 5};
  EXPECT_VPR_ERROR(KMeans(p, 4, 2, Options(2)), "");
}

TEST(KMeans, RejectsBadInput) {
  const float p[] = {1, 2, 3, 4, 5, 6};
  EXPECT_VPR_ERROR(KMeans(p, 3, 2, Options(4)), "3 regional features", "4 words");
  EXPECT_VPR_ERROR(KMeans(p, 3, 2, Options(0)), "positive");
  EXPECT_VPR_ERROR(KMeans(p, 3, 0, Options(1)), "K");
  KMeansOptions o = Options(2);
  o.max_iterations = -1;
  EXPECT_VPR_ERROR(KMeans(p, 3, 2, o), "max_iterations");
}

}  // namespace
}  // namespace vpr
