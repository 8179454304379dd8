#include "vlad/nearest_word.h"

#include <Eigen/Core>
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
  const std::vector<double> f_norms = SquaredNorms(features, n, K);
  double c_max = 0.0;
  for (double c : centroid_sq_norms) c_max = std::max(c_max, c);
  std::vector<double> approx(V);
  for (int i = 0; i < n; ++i) {
    const float* f = features + static_cast<size_t>(i) * K;
    double best = std::numeric_limits<double>::infinity();
    for (int u = 0; u < V; ++u) {
      approx[u] = centroid_sq_norms[u] - 2.0 * static_cast<double>(G(i, u));
      best = std::min(best, approx[u]);
    }
    // Bound on the float product's error: |f.c| <= ||f|| ||c||, relative error ~ K * 2^-24.
    const double slack = 4.0 * K * 6.0e-8 * (f_norms[i] + c_max) + 1e-30;
    int best_u = -1;
    double best_exact = std::numeric_limits<double>::infinity();
    for (int u = 0; u < V; ++u) {
      if (approx[u] > best + slack) continue;
      const double d = ExactSquaredDistance(f, centroids + static_cast<size_t>(u) * K, K);
      if (d < best_exact) {  // strict: ties keep the lower index
        best_exact = d;
        best_u = u;
      }
    }
    // No candidate means the row (or its distance) is not finite: never return an invalid word.
    VPR_CHECK(best_u >= 0, "nearest word: feature row ", i, " holds a non-finite value");
    words[i] = best_u;
    if (distances) (*distances)[i] = best_exact;
  }
  return words;
}

}  // namespace vpr
