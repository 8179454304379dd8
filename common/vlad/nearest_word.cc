#include "vlad/nearest_word.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>

#include "util/check.h"
#include "vlad/distinct_rows.h"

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

// Feature rows per matrix product: bounds the product's buffers (kRowBlock x (K + V) floats, and
// Eigen's packed blocks) whatever n is, so encoding an image allocates no more than ~0.5 MB at a time.
constexpr int kRowBlock = 96;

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

// ||a - b||^2 in double with kLanes partial sums: the terms of ExactSquaredDistance, added in another
// order.
double LanewiseSquaredDistance(const float* a, const float* b, int K) {
  double lane[kLanes] = {};
  int k = 0;
  for (; k + kLanes <= K; k += kLanes)
    for (int l = 0; l < kLanes; ++l) {
      const double d = static_cast<double>(a[k + l]) - static_cast<double>(b[k + l]);
      lane[l] += d * d;
    }
  double s = 0.0;
  for (; k < K; ++k) {
    const double d = static_cast<double>(a[k]) - static_cast<double>(b[k]);
    s += d * d;
  }
  for (double v : lane) s += v;
  return s;
}

// Relative margin x such that, for two sums of K non-negative terms each added in two orders (lane-wise
// L, in order S), L1 > L2 (1 + x) implies S1 > S2. Any order's sum is within a relative
// g ~ (K + 1) 2^-53 of the exact one, so x = ((1 + g) / (1 - g))^2 - 1 ~ 4g would do; 8g leaves room.
double SummationBound(int K) { return 8.0 * (K + 1) * std::numeric_limits<double>::epsilon() / 2.0 * 1.01; }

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

struct Nearest {
  int32_t word = -1;
  double distance = 0.0;  // exact squared distance; only evaluated when `exact` was asked for
};

// The nearest of the V centroids to f from the row g of its float dot products with them: every word
// within the products' rounding bound of the best is a candidate; a lone candidate is the answer, more
// are compared exactly in double (always when `exact`).
Nearest FromScreen(const float* f, double f_norm, const float* g, const float* centroids,
                   const std::vector<double>& centroid_sq_norms, double c_max, int V, int K, bool exact,
                   std::vector<double>& approx, std::vector<int>& candidates) {
  for (int u = 0; u < V; ++u) approx[u] = centroid_sq_norms[u] - 2.0 * static_cast<double>(g[u]);
  // Bound on the float product's error: |f.c| <= ||f|| ||c||, relative error ~ K * 2^-24.
  const double limit = LanewiseMinimum(approx.data(), V) + 4.0 * K * 6.0e-8 * (f_norm + c_max) + 1e-30;
  int count = 0;
  for (int u = 0; u < V; ++u)
    if (!(approx[u] > limit)) candidates[count++] = u;
  if (count > 1) {
    // Lane-wise distances first: a candidate farther than the nearest by more than both orders'
    // rounding can bound cannot be nearest in the in-order sum either, so only near-ties go on.
    double nearest = std::numeric_limits<double>::infinity();
    for (int j = 0; j < count; ++j) {
      approx[j] = LanewiseSquaredDistance(f, centroids + static_cast<size_t>(candidates[j]) * K, K);
      nearest = std::min(nearest, approx[j]);
    }
    const double tie_band = nearest * (1.0 + SummationBound(K));
    int kept = 0;
    for (int j = 0; j < count; ++j)
      if (approx[j] <= tie_band) candidates[kept++] = candidates[j];
    count = kept;
  }
  Nearest best;
  if (count == 1 && !exact) {
    best.word = candidates[0];
    return best;
  }
  best.distance = std::numeric_limits<double>::infinity();
  for (int j = 0; j < count; ++j) {
    const int u = candidates[j];
    const double d = ExactSquaredDistance(f, centroids + static_cast<size_t>(u) * K, K);
    if (d < best.distance) {  // strict: ties keep the lower index
      best.distance = d;
      best.word = u;
    }
  }
  return best;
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
  std::vector<double> f_norms(n);
  for (int i = 0; i < n; ++i) {
    f_norms[i] = LanewiseSquaredNorm(features + static_cast<size_t>(i) * K, K);
    // A non-finite row has no nearest word: never return an invalid one.
    VPR_CHECK(std::isfinite(f_norms[i]), "nearest word: feature row ", i, " holds a non-finite value");
  }
  // Rows with the same bits have the same nearest word: each is screened once, in blocks of
  // kRowBlock rows gathered for one matrix product.
  const DistinctRows distinct = FindDistinctRows(features, n, K);
  const int m = static_cast<int>(distinct.first.size());
  Eigen::Map<const RowMatrixF> C(centroids, V, K);
  double c_max = 0.0;
  for (double c : centroid_sq_norms) c_max = std::max(c_max, c);
  RowMatrixF F(std::min(m, kRowBlock), K), G(std::min(m, kRowBlock), V);
  std::vector<double> approx(V);
  std::vector<int> candidates(V);
  std::vector<Nearest> nearest(m);
  for (int j0 = 0; j0 < m; j0 += kRowBlock) {
    const int rows = std::min(kRowBlock, m - j0);
    for (int r = 0; r < rows; ++r)
      std::copy_n(features + static_cast<size_t>(distinct.first[j0 + r]) * K, K, F.data() + static_cast<size_t>(r) * K);
    G.topRows(rows).noalias() = F.topRows(rows) * C.transpose();  // rows x V dot products
    for (int r = 0; r < rows; ++r) {
      const int i = distinct.first[j0 + r];
      nearest[j0 + r] = FromScreen(features + static_cast<size_t>(i) * K, f_norms[i], G.data() + static_cast<size_t>(r) * V,
                                   centroids, centroid_sq_norms, c_max, V, K, distances != nullptr, approx, candidates);
      VPR_CHECK(nearest[j0 + r].word >= 0, "nearest word: feature row ", i, " holds a non-finite value");
    }
  }
  for (int i = 0; i < n; ++i) {
    words[i] = nearest[distinct.of[i]].word;
    if (distances) (*distances)[i] = nearest[distinct.of[i]].distance;
  }
  return words;
}

}  // namespace vpr
