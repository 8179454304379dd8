// A reference proposed for one query, with what the decision layer knows of it: where it is (source,
// frame), its VLAD cosine, its final score and the spatial inliers behind it. The unit that re-ranking,
// margins, the matcher's answers and the shard merge all pass around.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace vpr {

struct Candidate {
  uint64_t id = 0;       // the reference's id (offline: its index in the reference traverse)
  std::string source;    // the reference's source (robot / camera)
  int64_t frame = 0;     // its frame within the source
  float cosine = 0.f;    // VLAD score (vlad/vlad_descriptor.h Score, or the database's)
  float score = 0.f;     // final score: cosine, or the re-ranked score (decision/single_image.h)
  int inliers = -1;      // spatially consistent region matches; -1: not re-ranked (no signature)
};

// Cosine order: higher cosine first, ties to the lower id (the database's order, db/top_k.h).
bool CosineBefore(const Candidate& a, const Candidate& b);
// Final order: higher final score first, then cosine order.
bool FinalBefore(const Candidate& a, const Candidate& b);

// The k first of `candidates` in cosine order (all when k >= size), sorted in cosine order.
std::vector<Candidate> SelectByCosine(std::vector<Candidate> candidates, int k);

}  // namespace vpr
