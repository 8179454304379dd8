#include "vlad/kmeans.h"

#include <opencv2/core/utility.hpp>

#include <algorithm>
#include <cmath>
#include <random>

#include "util/check.h"
#include "vlad/nearest_word.h"

namespace vpr {

void KMeansOptions::Check() const {
  VPR_CHECK(clusters > 0, "k-means: the number of words V must be positive, got ", clusters);
  VPR_CHECK(max_iterations >= 0, "k-means: max_iterations must be >= 0, got ", max_iterations);
}

namespace {

// Uniform in [0, 1) from the engine's raw bits: the same sequence with every standard library.
double Uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

double SquaredDistance(const float* a, const float* b, int K) {
  double s = 0.0;
  for (int k = 0; k < K; ++k) {
    const double d = static_cast<double>(a[k]) - b[k];
    s += d * d;
  }
  return s;
}

// Rows are split into fixed chunks so each row's result is independent of the thread count.
void AssignParallel(const std::vector<float>& centroids, int V, int K, const float* points, int n,
                    std::vector<int32_t>& labels, std::vector<double>& dist) {
  const std::vector<double> norms = SquaredNorms(centroids.data(), V, K);
  constexpr int kChunk = 1024;
  const int chunks = (n + kChunk - 1) / kChunk;
  cv::parallel_for_(cv::Range(0, chunks), [&](const cv::Range& range) {
    for (int ch = range.start; ch < range.end; ++ch) {
      const int begin = ch * kChunk, count = std::min(kChunk, n - begin);
      std::vector<double> d;
      const std::vector<int32_t> w =
          NearestWords(centroids.data(), norms, V, K, points + static_cast<size_t>(begin) * K, count, &d);
      std::copy(w.begin(), w.end(), labels.begin() + begin);
      std::copy(d.begin(), d.end(), dist.begin() + begin);
    }
  });
}

// k-means++ (Arthur & Vassilvitskii 2007): each next seed drawn with probability proportional to D^2.
std::vector<float> SeedPlusPlus(const float* points, int n, int K, int V, std::mt19937_64& rng) {
  std::vector<float> centroids(static_cast<size_t>(V) * K);
  std::vector<double> d2(n);
  int chosen = static_cast<int>(Uniform01(rng) * n);
  for (int u = 0; u < V; ++u) {
    std::copy_n(points + static_cast<size_t>(chosen) * K, K, centroids.begin() + static_cast<size_t>(u) * K);
    const float* c = &centroids[static_cast<size_t>(u) * K];
    cv::parallel_for_(cv::Range(0, n), [&](const cv::Range& r) {
      for (int i = r.start; i < r.end; ++i) {
        const double d = SquaredDistance(points + static_cast<size_t>(i) * K, c, K);
        d2[i] = (u == 0) ? d : std::min(d2[i], d);
      }
    });
    if (u + 1 == V) break;
    double total = 0.0;
    for (double d : d2) total += d;
    if (total <= 0.0) {  // all points coincide with seeds: take the next unused index
      chosen = (chosen + 1) % n;
      continue;
    }
    const double target = Uniform01(rng) * total;
    double acc = 0.0;
    chosen = n - 1;
    for (int i = 0; i < n; ++i) {
      acc += d2[i];
      if (acc > target) {
        chosen = i;
        break;
      }
    }
  }
  return centroids;
}

}  // namespace

KMeansResult KMeans(const float* points, int n, int K, const KMeansOptions& options,
                    const std::function<void(int, int)>& on_iteration) {
  options.Check();
  const int V = options.clusters;
  VPR_CHECK(K > 0, "k-means: feature dimension K must be positive");
  VPR_CHECK(n >= V, "k-means: ", n, " regional features cannot make ", V,
            " words; use more training images or a smaller V");
  for (size_t i = 0; i < static_cast<size_t>(n) * K; ++i)
    VPR_CHECK(std::isfinite(points[i]), "k-means: training feature ", i / K, " holds a non-finite value");
  std::mt19937_64 rng(options.seed);
  KMeansResult result;
  result.centroids = SeedPlusPlus(points, n, K, V, rng);

  std::vector<int32_t> labels(n, -1), next(n);
  std::vector<double> dist(n);
  for (int it = 0; it < options.max_iterations; ++it) {
    AssignParallel(result.centroids, V, K, points, n, next, dist);
    int changed = 0;
    for (int i = 0; i < n; ++i) changed += next[i] != labels[i];
    labels.swap(next);
    result.iterations = it + 1;

    std::vector<double> sum(static_cast<size_t>(V) * K, 0.0);
    std::vector<int> count(V, 0);
    for (int i = 0; i < n; ++i) {
      double* s = &sum[static_cast<size_t>(labels[i]) * K];
      const float* p = points + static_cast<size_t>(i) * K;
      for (int k = 0; k < K; ++k) s[k] += p[k];
      ++count[labels[i]];
    }
    // An empty word takes the point farthest from its centroid (deterministic; keeps V words).
    for (int u = 0; u < V; ++u) {
      if (count[u] > 0) continue;
      const int far = static_cast<int>(std::max_element(dist.begin(), dist.end()) - dist.begin());
      dist[far] = 0.0;
      --count[labels[far]];
      const float* p = points + static_cast<size_t>(far) * K;
      double* s_old = &sum[static_cast<size_t>(labels[far]) * K];
      for (int k = 0; k < K; ++k) s_old[k] -= p[k];
      labels[far] = u;
      count[u] = 1;
      double* s = &sum[static_cast<size_t>(u) * K];
      for (int k = 0; k < K; ++k) s[k] = p[k];
      ++changed;
    }
    for (int u = 0; u < V; ++u) {
      if (count[u] == 0) continue;  // a point moved out left it empty; it keeps its old centroid
      for (int k = 0; k < K; ++k)
        result.centroids[static_cast<size_t>(u) * K + k] = static_cast<float>(sum[static_cast<size_t>(u) * K + k] / count[u]);
    }
    if (on_iteration) on_iteration(it + 1, changed);
    if (changed == 0) {
      result.converged = true;
      break;
    }
  }
  AssignParallel(result.centroids, V, K, points, n, next, dist);
  result.inertia = 0.0;
  for (double d : dist) result.inertia += d;
  return result;
}

}  // namespace vpr
