// k-means (k-means++ seeding, Lloyd iterations) for learning a vocabulary of regional words.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

namespace vpr {

struct KMeansOptions {
  int clusters = 256;           // V (the paper: 64, 128, 256; 256 measured best with N=400, docs/results.md)
  int max_iterations = 100;     // Lloyd iterations at most; stops earlier when no assignment changes
  uint64_t seed = 20190101;     // fixed seed: the same data give the same centroids
  void Check() const;
};

struct KMeansResult {
  std::vector<float> centroids;  // clusters x K row-major
  int iterations = 0;            // Lloyd iterations run
  bool converged = false;        // no assignment changed in the last iteration
  double inertia = 0.0;          // sum of squared distances to the assigned centroid
};

// Clusters the n rows (K floats each) of `points`. Assignment runs in parallel over the rows; the
// result does not depend on the number of threads. Needs n >= clusters.
// `on_iteration(iteration, changed_assignments)` is called after each Lloyd iteration, if set.
KMeansResult KMeans(const float* points, int n, int K, const KMeansOptions& options,
                    const std::function<void(int, int)>& on_iteration = nullptr);

}  // namespace vpr
