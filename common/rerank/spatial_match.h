// Spatial verification of one query against one reference by their region signatures (issue 12,
// section 1): mutual nearest-neighbour region matches by code distance, then the matches whose
// box-centre displacement agrees with the consensus displacement are the inliers.
#pragma once

#include <vector>

#include "rerank/region_signature.h"

namespace vpr {

// One region correspondence: region indices into the query's and the reference's signature.
struct RegionPair {
  int query = 0;
  int reference = 0;
  bool operator==(const RegionPair& o) const { return query == o.query && reference == o.reference; }
};

struct SpatialMatch {
  int matches = 0;             // mutual nearest neighbours
  int inliers = 0;             // of them, within the tolerance of the consensus displacement
  float shift_rows = 0.f;      // consensus displacement, query box centre minus reference box centre,
  float shift_cols = 0.f;      //   in feature-map cells (multiples of 0.5)
  std::vector<RegionPair> inlier_pairs;  // the inliers, in query region order (for drawing)
};

// Region i of the query and j of the reference match when j is i's nearest reference region and i
// is j's nearest query region by CodeDistance; ties go to the lower index on both sides. In query
// region order. Empty when either signature is empty. Throws when the code sizes differ.
std::vector<RegionPair> MutualNearestNeighbours(const RegionSignature& query, const RegionSignature& reference);

// Displacement of a match: centre of the query box minus centre of the reference box, per axis,
// where a box [r0, r1) x [c0, c1) has its centre at ((r0 + r1) / 2, (c0 + c1) / 2). The consensus is
// the displacement of the match that the most matches agree with (|difference| <= tolerance on both
// axes); ties: the earliest match in query order. Its supporters are the inliers. tolerance >= 0 cells.
SpatialMatch VerifySpatially(const RegionSignature& query, const RegionSignature& reference, float tolerance);

}  // namespace vpr
