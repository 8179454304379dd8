#include "vlad/nearest_word.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>

#include "util/check.h"

namespace vpr {

namespace {
using RowMatrixF = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

double ExactSquaredDistance(const float* a, const float* b, int K) {
  double s = 0.0;
  for (int k = 0; k < K; ++k) {
    const double d = static_cast<double>(a[k]) - static_cast<double>(b[k]);
    s += d * d;
  }
  return s;
}

// The loops below keep kLanes independent partial results, so that they vectorise without -ffast-math.
constexpr int kLanes = 8;

// ||x||^2 in double with kLanes partial sums; only sizes the screen's rounding bound.
double LanewiseSquaredNorm(const float* x, int K) {
  double lane[kLanes] = {};
  int k = 0;
  for (; k + kLanes <= K; k += kLanes)
    for (int l = 0; l < kLanes; ++l) lane[l] += static_cast<double>(x[k + l]) * x[k + l];
  double s = 0.0;
  for (; k < K; ++k) s += static_cast<double>(x[k]) * x[k];
  for (double v : lane) s += v;
  return s;
}

// Smallest of v[0..count), NaN ignored (infinity when all are NaN); the minimum of numbers does not
// depend on the order they are compared in.
double LanewiseMinimum(const double* v, int count) {
  double lane[kLanes];
  std::fill(lane, lane + kLanes, std::numeric_limits<double>::infinity());
  int u = 0;
  for (; u + kLanes <= count; u += kLanes)
    for (int l = 0; l < kLanes; ++l) lane[l] = v[u + l] < lane[l] ? v[u + l] : lane[l];
  double m = std::numeric_limits<double>::infinity();
  for (; u < count; ++u) m = v[u] < m ? v[u] : m;
  for (double x : lane) m = x < m ? x : m;
  return m;
}
}  // namespace

std::vector<double> SquaredNorms(const float* data, int rows, int cols) {
  std::vector<double> out(rows);
  for (int i = 0; i < rows; ++i) {
    double s = 0.0;
    const float* x = data + static_cast<size_t>(i) * cols;
    for (int k = 0; k < cols; ++k) s += static_cast<double>(x[k]) * x[k];
    out[i] = s;
  }
  return out;
}

std::vector<int32_t> NearestWords(const float* centroids, const std::vector<double>& centroid_sq_norms, int V,
                                  int K, const float* features, int n, std::vector<double>* distances) {
  std::vector<int32_t> words(n, 0);
  if (distances) distances->assign(n, 0.0);
  if (n == 0) return words;
  Eigen::Map<const RowMatrixF> F(features, n, K);
  Eigen::Map<const RowMatrixF> C(centroids, V, K);
  const RowMatrixF G = F * C.transpose();  // n x V dot products
  double c_max = 0.0;
  for (double c : centroid_sq_norms) c_max = std::max(c_max, c);
  std::vector<double> approx(V);
  std::vector<int> candidates(V);
  for (int i = 0; i < n; ++i) {
    const float* f = features + static_cast<size_t>(i) * K;
    const double f_norm = LanewiseSquaredNorm(f, K);
    // A non-finite row has no nearest word: never return an invalid one.
    VPR_CHECK(std::isfinite(f_norm), "nearest word: feature row ", i, " holds a non-finite value");
    const float* g = G.data() + static_cast<size_t>(i) * V;
    for (int u = 0; u < V; ++u) approx[u] = centroid_sq_norms[u] - 2.0 * static_cast<double>(g[u]);
    // Bound on the float product's error: |f.c| <= ||f|| ||c||, relative error ~ K * 2^-24.
    const double limit = LanewiseMinimum(approx.data(), V) + 4.0 * K * 6.0e-8 * (f_norm + c_max) + 1e-30;
    int count = 0;
    for (int u = 0; u < V; ++u)
      if (!(approx[u] > limit)) candidates[count++] = u;
    // One candidate is the nearest word (the bound keeps every word as near as the nearest); only a
    // caller that wants the distance needs it evaluated.
    if (count == 1 && !distances) {
      words[i] = candidates[0];
      continue;
    }
    int best_u = -1;
    double best_exact = std::numeric_limits<double>::infinity();
    for (int j = 0; j < count; ++j) {
      const int u = candidates[j];
      const double d = ExactSquaredDistance(f, centroids + static_cast<size_t>(u) * K, K);
      if (d < best_exact) {  // strict: ties keep the lower index
        best_exact = d;
        best_u = u;
      }
    }
    VPR_CHECK(best_u >= 0, "nearest word: feature row ", i, " holds a non-finite value");
    words[i] = best_u;
    if (distances) (*distances)[i] = best_exact;
  }
  return words;
}

}  // namespace vpr
