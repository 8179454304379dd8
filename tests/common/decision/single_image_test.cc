// The single-image decision (common/decision/single_image.h): the K best by cosine, re-scored by
// hand-built signatures (tests/common/testing/hand_signature.h), ordered, the margin; and the shard merge.
#include "decision/single_image.h"

#include <gtest/gtest.h>

#include <map>
#include <random>

#include "testing/hand_signature.h"
#include "testing/test_support.h"

namespace vpr {
namespace {

using testing::HandQuery;
using testing::HandReference;

Candidate C(uint64_t id, int64_t frame, float cosine) { return {id, "map", frame, cosine, 0.f, -1}; }

SingleImageOptions Options(int k, float weight) {
  SingleImageOptions o;
  o.candidates = k;
  o.tolerance = 1.0f;
  o.weight = weight;
  o.margin.window = 3;
  return o;
}

TEST(SingleImage, RerankedScoreFormula) {
  EXPECT_FLOAT_EQ(RerankedScore(0.3f, 20, 200, Options(10, 1.0f)), 0.4f);
  EXPECT_FLOAT_EQ(RerankedScore(0.3f, 20, 200, Options(10, 4.0f)), 0.7f);
  EXPECT_FLOAT_EQ(RerankedScore(-0.1f, 0, 200, Options(10, 4.0f)), -0.1f);
}

TEST(SingleImage, ReranksTheKBestByCosine) {
  // The hand query has 6 regions; against the hand reference 4 inliers (tolerance 1), against itself 6.
  const RegionSignature query = HandQuery(), other = HandReference();
  std::map<uint64_t, const RegionSignature*> signatures = {{1, nullptr}, {2, &other}, {3, &query}, {4, &query}};
  const std::vector<Candidate> candidates = {C(4, 300, 0.2f), C(2, 101, 0.45f), C(1, 100, 0.5f), C(3, 200, 0.4f)};
  const auto of = [&](const Candidate& c) { return signatures.at(c.id); };
  // K = 3: id 4 (cosine 0.2) is not re-scored at all. Weight 0.3:
  //   id 1: no signature -> 0.5, inliers -1;  id 2: 0.45 + 0.3 * 4/6 = 0.65;  id 3: 0.4 + 0.3 * 6/6 = 0.7.
  SingleImageDecision d = DecideSingleImage(query, candidates, of, Options(3, 0.3f));
  EXPECT_TRUE(d.reranked);
  ASSERT_EQ(d.candidates.size(), 3u);
  EXPECT_EQ(d.candidates[0].id, 3u);
  EXPECT_FLOAT_EQ(d.candidates[0].score, 0.7f);
  EXPECT_EQ(d.candidates[0].inliers, 6);
  EXPECT_EQ(d.candidates[1].id, 2u);
  EXPECT_FLOAT_EQ(d.candidates[1].score, 0.65f);
  EXPECT_EQ(d.candidates[1].inliers, 4);
  EXPECT_EQ(d.candidates[2].id, 1u);
  EXPECT_FLOAT_EQ(d.candidates[2].score, 0.5f);
  EXPECT_EQ(d.candidates[2].inliers, -1);
  EXPECT_FLOAT_EQ(d.candidates[2].cosine, 0.5f);
  // Best frame 200; frames 101 and 100 are outside its +-3: runner-up 0.65.
  EXPECT_NEAR(d.margin, 0.05f, 1e-6);

  // Re-ranking off: the cosine order, scores = cosine, margin over cosines (best 100, 101 inside,
  // 200 outside: 0.5 - 0.4).
  SingleImageOptions off = Options(3, 0.3f);
  off.rerank = false;
  d = DecideSingleImage(query, candidates, of, off);
  EXPECT_FALSE(d.reranked);
  EXPECT_EQ(d.candidates[0].id, 1u);
  EXPECT_EQ(d.candidates[1].id, 2u);
  EXPECT_EQ(d.candidates[2].id, 3u);
  for (const Candidate& c : d.candidates) {
    EXPECT_EQ(c.score, c.cosine);
    EXPECT_EQ(c.inliers, -1);
  }
  EXPECT_FLOAT_EQ(d.margin, 0.5f - 0.4f);
  // A query without a signature: not re-ranked either.
  EXPECT_FALSE(DecideSingleImage(RegionSignature{}, candidates, of, Options(3, 0.3f)).reranked);
  // Fewer candidates than K: all of them.
  EXPECT_EQ(DecideSingleImage(query, {C(9, 0, 0.1f)}, nullptr, Options(3, 0.3f)).candidates.size(), 1u);
}

TEST(SingleImage, RefusesBadOptions) {
  EXPECT_VPR_ERROR(DecideSingleImage(HandQuery(), {}, nullptr, Options(0, 1.f)), "at least 1", "0");
  EXPECT_VPR_ERROR(DecideSingleImage(HandQuery(), {}, nullptr, Options(3, -1.f)), "weight", "-1");
  SingleImageOptions o = Options(3, 1.f);
  o.tolerance = -2.f;
  EXPECT_VPR_ERROR(DecideSingleImage(HandQuery(), {}, nullptr, o), "tolerance", "-2");
}

TEST(SingleImage, ShardMergeEqualsTheUnshardedDecision) {
  // 60 references over two sources, cosines drawn at random (with ties), signatures from a pool of
  // three (none, the hand reference: 4 inliers, the query itself: 6), split over 3 shards by id.
  const RegionSignature query = HandQuery(), other = HandReference();
  const RegionSignature* pool[] = {nullptr, &other, &query};
  std::mt19937 rng(7);
  std::vector<Candidate> all;
  std::map<uint64_t, const RegionSignature*> signatures;
  for (uint64_t id = 1; id <= 60; ++id) {
    Candidate c{id, id % 2 ? "a" : "b", static_cast<int64_t>(rng() % 40), static_cast<float>(rng() % 20) / 40.f,
                0.f, -1};
    all.push_back(c);
    signatures[id] = pool[rng() % 3];
  }
  const auto of = [&](const Candidate& c) { return signatures.at(c.id); };
  for (int k : {1, 5, 10, 25}) {
    const SingleImageOptions o = Options(k, 0.5f);
    const SingleImageDecision whole = DecideSingleImage(query, all, of, o);
    std::vector<SingleImageDecision> shards;
    for (int s = 0; s < 3; ++s) {
      std::vector<Candidate> part;
      for (const Candidate& c : all)
        if (static_cast<int>(c.id % 3) == s) part.push_back(c);
      shards.push_back(DecideSingleImage(query, part, of, o));
    }
    const SingleImageDecision merged = MergeSingleImage(shards, o);
    ASSERT_EQ(merged.candidates.size(), whole.candidates.size()) << "K " << k;
    for (size_t i = 0; i < whole.candidates.size(); ++i) {
      EXPECT_EQ(merged.candidates[i].id, whole.candidates[i].id) << "K " << k << " rank " << i;
      EXPECT_EQ(merged.candidates[i].score, whole.candidates[i].score);
      EXPECT_EQ(merged.candidates[i].inliers, whole.candidates[i].inliers);
    }
    EXPECT_EQ(merged.margin, whole.margin) << "K " << k;
    EXPECT_TRUE(merged.reranked);
  }
}

}  // namespace
}  // namespace vpr
