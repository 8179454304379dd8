// Nearest-centroid assignment shared by k-means training and VLAD encoding.
#pragma once

#include <cstdint>
#include <vector>

namespace vpr {

// For each of the n rows of `features` (n x K, row-major) the index of the nearest of the V rows of
// `centroids` (V x K) by squared Euclidean distance; ties go to the lower index.
// `centroid_sq_norms` holds ||c_u||^2 for each centroid (see SquaredNorms).
// Distances are screened with one matrix product (||c||^2 - 2 f.c), then the few candidates within the
// product's rounding bound of the best are compared exactly in double, so the answer equals a direct
// evaluation of ||f - c||^2 (a lone candidate is the answer without it). Optional `distances` receives
// the exact squared distance of each row. Throws on a row holding a non-finite value.
std::vector<int32_t> NearestWords(const float* centroids, const std::vector<double>& centroid_sq_norms, int V,
                                  int K, const float* features, int n, std::vector<double>* distances = nullptr);

// ||row||^2 of each of the `rows` rows (each `cols` floats), accumulated in double.
std::vector<double> SquaredNorms(const float* data, int rows, int cols);

}  // namespace vpr
