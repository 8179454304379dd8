// Top-k selection (common/db/top_k.h): order, ties to the lower id, k beyond the candidates, NaN;
// TopKCollector against SelectTopK, and its exact merge over disjoint parts (how a search splits).
#include "db/top_k.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace vpr {
namespace {

std::vector<ReferenceId> IdsOf(const std::vector<Match>& matches) {
  std::vector<ReferenceId> ids;
  for (const Match& m : matches) ids.push_back(m.id);
  return ids;
}

TEST(TopK, BestScoresFirstTiesToLowerId) {
  const std::vector<Match> candidates = {{7, 0.5f}, {3, 2.f}, {9, -1.f}, {4, 0.5f}, {1, 0.5f}, {8, 3.f}};
  EXPECT_EQ(IdsOf(SelectTopK(candidates, 6)), (std::vector<ReferenceId>{8, 3, 1, 4, 7, 9}));
  // The cut falls inside the tie at 0.5: the lower ids are kept.
  EXPECT_EQ(IdsOf(SelectTopK(candidates, 3)), (std::vector<ReferenceId>{8, 3, 1}));
  EXPECT_EQ(IdsOf(SelectTopK(candidates, 4)), (std::vector<ReferenceId>{8, 3, 1, 4}));
  const std::vector<Match> top2 = SelectTopK(candidates, 2);
  ASSERT_EQ(top2.size(), 2u);
  EXPECT_EQ(top2[0].score, 3.f);
  EXPECT_EQ(top2[1].score, 2.f);
}

TEST(TopK, KBeyondCandidatesReturnsAllSorted) {
  EXPECT_EQ(IdsOf(SelectTopK({{2, 1.f}, {1, 1.f}, {3, 5.f}}, 100)), (std::vector<ReferenceId>{3, 1, 2}));
  EXPECT_TRUE(SelectTopK({}, 5).empty());
}

TEST(TopK, NanRanksBelowEveryNumber) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const std::vector<Match> candidates = {{1, nan}, {2, -inf}, {3, 0.f}, {4, nan}, {5, inf}};
  EXPECT_EQ(IdsOf(SelectTopK(candidates, 5)), (std::vector<ReferenceId>{5, 3, 2, 1, 4}));
  EXPECT_EQ(IdsOf(SelectTopK(candidates, 3)), (std::vector<ReferenceId>{5, 3, 2}));
}

TEST(TopK, SelectionMatchesFullSortOnManyCandidates) {
  // Scores with many ties (i % 17) over ids in scrambled order; expected order built by hand rule.
  std::vector<Match> candidates;
  for (ReferenceId i = 0; i < 500; ++i) candidates.push_back({(i * 7919) % 500 + 1, static_cast<float>(i % 17)});
  const std::vector<Match> top = SelectTopK(candidates, 40);
  ASSERT_EQ(top.size(), 40u);
  for (size_t i = 1; i < top.size(); ++i) {
    EXPECT_TRUE(top[i - 1].score > top[i].score || (top[i - 1].score == top[i].score && top[i - 1].id < top[i].id))
        << "position " << i;
  }
  // 16 is the highest score; 500 / 17 rounds to 29 or 30 candidates hold it, so 40 reaches score 15.
  size_t with16 = 0;
  for (const Match& m : candidates) with16 += m.score == 16.f;
  for (size_t i = 0; i < top.size(); ++i) EXPECT_EQ(top[i].score, i < with16 ? 16.f : 15.f) << i;
  // The score-15 entries kept are the lowest ids holding 15.
  std::vector<ReferenceId> ids15;
  for (const Match& m : candidates)
    if (m.score == 15.f) ids15.push_back(m.id);
  std::sort(ids15.begin(), ids15.end());
  for (size_t i = with16; i < top.size(); ++i) EXPECT_EQ(top[i].id, ids15[i - with16]) << i;
}

TEST(TopK, CollectorsOfDisjointPartsMergeToTheSelectedTopK) {
  std::vector<Match> candidates;
  for (ReferenceId i = 0; i < 300; ++i) candidates.push_back({(i * 7919) % 300 + 1, static_cast<float>(i % 13)});
  candidates.push_back({301, std::numeric_limits<float>::quiet_NaN()});
  const std::vector<Match> whole = SelectTopK(candidates, 25);
  for (size_t parts : {1u, 2u, 3u, 7u}) {
    TopKCollector merged(25);
    for (size_t p = 0; p < parts; ++p) {
      TopKCollector part(25);
      for (size_t i = candidates.size() * p / parts; i < candidates.size() * (p + 1) / parts; ++i)
        part.Offer(candidates[i]);
      for (const Match& m : part.Take()) merged.Offer(m);
    }
    EXPECT_EQ(IdsOf(merged.Take()), IdsOf(whole)) << parts << " parts";
  }
  TopKCollector none(0);
  none.Offer({1, 1.f});
  EXPECT_TRUE(none.Take().empty());
  // NaN ranks last in the collector too.
  TopKCollector all(400);
  for (const Match& m : candidates) all.Offer(m);
  EXPECT_EQ(all.Take().back().id, 301u);
}

}  // namespace
}  // namespace vpr
