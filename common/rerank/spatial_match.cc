#include "rerank/spatial_match.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>

#include "rerank/region_code.h"
#include "util/check.h"

namespace vpr {

namespace {

constexpr int kWords = kRegionCodeBytes / 8;

// Codes as 64-bit words, word-major (word w of region i at [w * n + i]) so that the distance loop over
// reference regions runs over contiguous words. Byte order does not matter: both sides are read alike
// and a Hamming distance only counts differing bits.
std::vector<uint64_t> WordMajorCodes(const RegionSignature& s) {
  std::vector<uint64_t> out(static_cast<size_t>(kWords) * s.count);
  for (int i = 0; i < s.count; ++i)
    for (int w = 0; w < kWords; ++w)
      std::memcpy(&out[static_cast<size_t>(w) * s.count + i], &s.codes[static_cast<size_t>(i) * kRegionCodeBytes + w * 8],
                  8);
  return out;
}

// Twice the box centre (integral: half-cell units).
int Centre2(uint8_t lo, uint8_t hi) { return int{lo} + int{hi}; }

}  // namespace

std::vector<RegionPair> MutualNearestNeighbours(const RegionSignature& query, const RegionSignature& reference) {
  std::vector<RegionPair> pairs;
  if (query.empty() || reference.empty()) return pairs;
  VPR_CHECK(query.code_bytes == kRegionCodeBytes && reference.code_bytes == kRegionCodeBytes,
            "region matching: codes of ", query.code_bytes, " and ", reference.code_bytes, " bytes, expected ",
            kRegionCodeBytes, " (signatures of another region code)");
  const int nq = query.count, nr = reference.count;
  const std::vector<uint64_t> q = WordMajorCodes(query), r = WordMajorCodes(reference);
  std::vector<int> best_ref(nq, 0);                                       // nearest reference region of each query region
  std::vector<int> best_query(nr, 0);                                     // nearest query region of each reference region
  std::vector<int> best_query_distance(nr, std::numeric_limits<int>::max());
  std::vector<int> distance(nr);
  for (int i = 0; i < nq; ++i) {
    // Three simple passes the compiler vectorises: distances, the row minimum, the column minima.
    for (int j = 0; j < nr; ++j) distance[j] = 0;
    for (int w = 0; w < kWords; ++w) {
      const uint64_t qw = q[static_cast<size_t>(w) * nq + i];
      const uint64_t* rw = &r[static_cast<size_t>(w) * nr];
      for (int j = 0; j < nr; ++j) distance[j] += __builtin_popcountll(qw ^ rw[j]);
    }
    int row_min = distance[0];
    for (int j = 1; j < nr; ++j) row_min = std::min(row_min, distance[j]);
    int best = 0;
    while (distance[best] != row_min) ++best;  // the first: ties to the lower index
    best_ref[i] = best;
    // Strictly smaller: an earlier query region keeps a tie.
    for (int j = 0; j < nr; ++j) {
      const bool closer = distance[j] < best_query_distance[j];
      best_query_distance[j] = closer ? distance[j] : best_query_distance[j];
      best_query[j] = closer ? i : best_query[j];
    }
  }
  for (int i = 0; i < nq; ++i)
    if (best_query[best_ref[i]] == i) pairs.push_back({i, best_ref[i]});
  return pairs;
}

SpatialMatch VerifySpatially(const RegionSignature& query, const RegionSignature& reference, float tolerance) {
  VPR_CHECK(std::isfinite(tolerance) && tolerance >= 0.f, "spatial verification: tolerance must be >= 0 cells, got ",
            tolerance);
  SpatialMatch result;
  const std::vector<RegionPair> pairs = MutualNearestNeighbours(query, reference);
  result.matches = static_cast<int>(pairs.size());
  if (pairs.empty()) return result;
  // Displacements in half cells, so that every comparison is exact.
  std::vector<int> dr(pairs.size()), dc(pairs.size());
  for (size_t m = 0; m < pairs.size(); ++m) {
    const uint8_t* a = &query.boxes[static_cast<size_t>(pairs[m].query) * 4];
    const uint8_t* b = &reference.boxes[static_cast<size_t>(pairs[m].reference) * 4];
    dr[m] = Centre2(a[0], a[1]) - Centre2(b[0], b[1]);
    dc[m] = Centre2(a[2], a[3]) - Centre2(b[2], b[3]);
  }
  const double limit = 2.0 * tolerance;
  auto agrees = [&](size_t m, size_t c) { return std::abs(dr[m] - dr[c]) <= limit && std::abs(dc[m] - dc[c]) <= limit; };
  size_t consensus = 0;
  int best_support = -1;
  for (size_t c = 0; c < pairs.size(); ++c) {
    int support = 0;
    for (size_t m = 0; m < pairs.size(); ++m) support += agrees(m, c);
    if (support > best_support) {
      best_support = support;
      consensus = c;
    }
  }
  result.inliers = best_support;
  result.shift_rows = static_cast<float>(dr[consensus]) / 2.f;
  result.shift_cols = static_cast<float>(dc[consensus]) / 2.f;
  for (size_t m = 0; m < pairs.size(); ++m)
    if (agrees(m, consensus)) result.inlier_pairs.push_back(pairs[m]);
  return result;
}

}  // namespace vpr
