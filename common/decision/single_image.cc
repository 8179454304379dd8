#include "decision/single_image.h"

#include <algorithm>
#include <cmath>

#include "rerank/spatial_match.h"
#include "util/check.h"

namespace vpr {

void SingleImageOptions::Check() const {
  VPR_CHECK(candidates >= 1, "decision: the candidate list needs at least 1 reference, got ", candidates);
  VPR_CHECK(std::isfinite(tolerance) && tolerance >= 0.f, "re-ranking: tolerance must be >= 0 cells, got ", tolerance);
  VPR_CHECK(std::isfinite(weight) && weight >= 0.f, "re-ranking: weight must be >= 0, got ", weight);
  margin.Check();
}

float RerankedScore(float cosine, int inliers, int query_regions, const SingleImageOptions& options) {
  return cosine + options.weight * static_cast<float>(inliers) / static_cast<float>(query_regions);
}

namespace {

SingleImageDecision Finish(std::vector<Candidate> list, bool reranked, const SingleImageOptions& options) {
  SingleImageDecision d;
  std::sort(list.begin(), list.end(), FinalBefore);
  d.margin = Margin(list, options.margin);
  d.candidates = std::move(list);
  d.reranked = reranked;
  return d;
}

}  // namespace

SingleImageDecision DecideSingleImage(const RegionSignature& query, std::vector<Candidate> candidates,
                                      const std::function<const RegionSignature*(const Candidate&)>& signature_of,
                                      const SingleImageOptions& options) {
  options.Check();
  std::vector<Candidate> list = SelectByCosine(std::move(candidates), options.candidates);
  const bool rerank = options.rerank && !query.empty();
  for (Candidate& c : list) {
    c.score = c.cosine;
    c.inliers = -1;
    if (!rerank) continue;
    const RegionSignature* s = signature_of ? signature_of(c) : nullptr;
    if (s == nullptr || s->empty()) continue;
    c.inliers = VerifySpatially(query, *s, options.tolerance).inliers;
    c.score = RerankedScore(c.cosine, c.inliers, query.count, options);
  }
  return Finish(std::move(list), rerank, options);
}

SingleImageDecision MergeSingleImage(const std::vector<SingleImageDecision>& shards, const SingleImageOptions& options) {
  options.Check();
  std::vector<Candidate> all;
  bool reranked = false;
  for (const SingleImageDecision& s : shards) {
    all.insert(all.end(), s.candidates.begin(), s.candidates.end());
    reranked = reranked || s.reranked;
  }
  return Finish(SelectByCosine(std::move(all), options.candidates), reranked, options);
}

}  // namespace vpr
