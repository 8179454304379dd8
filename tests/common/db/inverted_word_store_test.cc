// The reference database (common/db/inverted_word_store.h through CreateDatabase): scores against
// independent dense dot products, top-k order and ties, source filters, validation, ids.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

#include "db/reference_database.h"
#include "db/db_test_support.h"
#include "testing/test_support.h"

namespace vpr {
namespace {

using testing::DenseDot;
using testing::IdsOf;
using testing::RandomDescriptor;
using testing::ScoreTolerance;
using testing::TopK;

VladDescriptor Make(int V, int K, std::vector<WordId> words, std::vector<float> values) {
  VladDescriptor d;
  d.V = V, d.K = K, d.words = std::move(words), d.values = std::move(values);
  return d;
}

std::unique_ptr<ReferenceDatabase> NewDatabase(int V, int K, int threads = 1) {
  DatabaseOptions options;
  options.vocabulary_id = "vocab-test";
  options.V = V;
  options.K = K;
  options.threads = threads;
  return CreateDatabase(options);
}

ReferenceInfo Info(const std::string& source, int64_t frame = 0) {
  ReferenceInfo info;
  info.source = source;
  info.frame = frame;
  return info;
}

TEST(ReferenceDatabase, HandComputedScoresAndOrder) {
  auto db = NewDatabase(4, 2);
  EXPECT_EQ(db->Add(Info("a"), Make(4, 2, {0}, {1, 2})), 1u);
  EXPECT_EQ(db->Add(Info("a"), Make(4, 2, {1, 3}, {1, 0, 0, 3})), 2u);
  EXPECT_EQ(db->Add(Info("a"), Make(4, 2, {2}, {5, 5})), 3u);
  EXPECT_EQ(db->Add(Info("a"), Make(4, 2, {0, 3}, {-1, 0, 1, 1})), 4u);
  const VladDescriptor query = Make(4, 2, {0, 3}, {2, 1, 0, -1});
  // By hand: 1: 2*1+1*2 = 4. 2: word 3 only, 0*0 + 3*-1 = -3. 3: no shared word, 0.
  // 4: word 0 -2, word 3 -1, total -3 (ties with 2; the lower id goes first).
  const std::vector<Match> all = db->Search(query, TopK(10));
  EXPECT_EQ(IdsOf(all), (std::vector<ReferenceId>{1, 3, 2, 4}));
  ASSERT_EQ(all.size(), 4u);
  EXPECT_EQ(all[0].score, 4.f);
  EXPECT_EQ(all[1].score, 0.f);
  EXPECT_EQ(all[2].score, -3.f);
  EXPECT_EQ(all[3].score, -3.f);
  EXPECT_EQ(IdsOf(db->Search(query, TopK(2))), (std::vector<ReferenceId>{1, 3}));
  EXPECT_EQ(IdsOf(db->Search(query, TopK(3))), (std::vector<ReferenceId>{1, 3, 2}));
}

TEST(ReferenceDatabase, EmptyQueryScoresZeroEverywhere) {
  auto db = NewDatabase(4, 2);
  db->Add(Info("a"), Make(4, 2, {1}, {1, 1}));
  db->Add(Info("a"), Make(4, 2, {}, {}));
  const std::vector<Match> all = db->Search(Make(4, 2, {}, {}), TopK(5));
  EXPECT_EQ(IdsOf(all), (std::vector<ReferenceId>{1, 2}));
  for (const Match& m : all) EXPECT_EQ(m.score, 0.f);
  EXPECT_TRUE(NewDatabase(4, 2)->Search(Make(4, 2, {0}, {1, 1}), TopK(3)).empty());
}

// (V, K, references, words per descriptor): Region-VLAD's shape, a K with a tail past the 32-wide
// kernel, tiny K, and descriptors filling most words.
class ScoreShapes : public ::testing::TestWithParam<std::tuple<int, int, int, int>> {};

TEST_P(ScoreShapes, ScoresEqualDenseDotProductsAndTopKIsTheBest) {
  const auto [V, K, N, n_words] = GetParam();
  std::mt19937 rng(V * 1000 + K * 10 + n_words);
  auto db = NewDatabase(V, K);
  std::vector<VladDescriptor> refs;
  for (int i = 0; i < N; ++i) {
    refs.push_back(RandomDescriptor(rng, V, K, n_words));
    ASSERT_EQ(db->Add(Info("s"), refs.back()), static_cast<ReferenceId>(i + 1));
  }
  for (int q = 0; q < 5; ++q) {
    const VladDescriptor query = RandomDescriptor(rng, V, K, n_words);
    const std::vector<Match> all = db->Search(query, TopK(N));
    ASSERT_EQ(all.size(), static_cast<size_t>(N));
    std::vector<std::pair<double, ReferenceId>> expected;  // (-dense score, id): ascending = best first
    for (const Match& m : all) {
      double sum_abs = 0.0;
      const double dense = DenseDot(query, refs[m.id - 1], &sum_abs);
      EXPECT_NEAR(m.score, dense, ScoreTolerance(sum_abs)) << "reference " << m.id;
      EXPECT_NEAR(m.score, Score(query, refs[m.id - 1]), ScoreTolerance(sum_abs)) << "reference " << m.id;
      expected.push_back({-dense, m.id});
    }
    std::sort(expected.begin(), expected.end());
    for (size_t i = 1; i < all.size(); ++i) EXPECT_GE(all[i - 1].score, all[i].score);
    // The k best are the k best of the double scores. Exact ties are references sharing no word
    // with the query (0 in float too, ranked by id); other gaps are wide with a fixed seed.
    const size_t k = static_cast<size_t>(N) / 4;
    for (size_t i = 1; i <= k; ++i) {
      const double gap = expected[i].first - expected[i - 1].first;
      ASSERT_TRUE(gap == 0.0 || gap > 1e-3) << "near tie at rank " << i << " (gap " << gap << "); change the seed";
    }
    const std::vector<Match> top = db->Search(query, TopK(static_cast<int>(k)));
    ASSERT_EQ(top.size(), k);
    for (size_t i = 0; i < k; ++i) EXPECT_EQ(top[i].id, expected[i].second) << "rank " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(Shapes, ScoreShapes,
                         ::testing::Values(std::make_tuple(128, 384, 60, 22), std::make_tuple(16, 45, 40, 5),
                                           std::make_tuple(8, 3, 30, 2), std::make_tuple(6, 64, 30, 6)));

TEST(ReferenceDatabase, IdenticalDescriptorsTieExactlyAndRankByLowerId) {
  std::mt19937 rng(7);
  auto db = NewDatabase(32, 100);
  const VladDescriptor twin = RandomDescriptor(rng, 32, 100, 10);
  std::vector<ReferenceId> twin_ids;
  for (int i = 0; i < 30; ++i) {
    // Others in between put each copy at a different row position of its blocks.
    for (int j = 0; j < i % 4; ++j) db->Add(Info("s"), RandomDescriptor(rng, 32, 100, 10));
    if (i % 6 == 0) twin_ids.push_back(db->Add(Info("s"), twin));
  }
  VladDescriptor query = twin;  // the twins score highest: <twin, twin> dominates
  const std::vector<Match> top = db->Search(query, TopK(static_cast<int>(twin_ids.size())));
  EXPECT_EQ(IdsOf(top), twin_ids);
  for (const Match& m : top) EXPECT_EQ(m.score, top[0].score) << "twin " << m.id << " scored differently";
  EXPECT_EQ(IdsOf(db->Search(query, TopK(2))), (std::vector<ReferenceId>{twin_ids[0], twin_ids[1]}));
}

TEST(ReferenceDatabase, SourceFiltersKeepKFromTheRest) {
  auto db = NewDatabase(2, 1);
  // Reference i scores i against the query {word 0: 1}: sources a (1..5), b (6..8), c (9).
  for (int i = 1; i <= 9; ++i)
    db->Add(Info(i <= 5 ? "a" : i <= 8 ? "b" : "c"), Make(2, 1, {0}, {static_cast<float>(i)}));
  const VladDescriptor query = Make(2, 1, {0}, {1});
  SearchParams params = TopK(3);
  EXPECT_EQ(IdsOf(db->Search(query, params)), (std::vector<ReferenceId>{9, 8, 7}));
  params.include_sources = {"a"};
  EXPECT_EQ(IdsOf(db->Search(query, params)), (std::vector<ReferenceId>{5, 4, 3}));
  params.include_sources = {"a", "c"};
  EXPECT_EQ(IdsOf(db->Search(query, params)), (std::vector<ReferenceId>{9, 5, 4}));
  params.include_sources = {};
  params.exclude_sources = {"c", "b"};
  EXPECT_EQ(IdsOf(db->Search(query, params)), (std::vector<ReferenceId>{5, 4, 3}));
  params.include_sources = {"b", "c"};
  params.exclude_sources = {"c"};  // exclusion wins over inclusion
  EXPECT_EQ(IdsOf(db->Search(query, params)), (std::vector<ReferenceId>{8, 7, 6}));
  params.include_sources = {"c"};
  EXPECT_TRUE(db->Search(query, params).empty());
  params.include_sources = {"nobody"};
  params.exclude_sources = {};
  EXPECT_TRUE(db->Search(query, params).empty());
  params.include_sources = {};
  params.exclude_sources = {"nobody"};
  EXPECT_EQ(db->Search(query, params).size(), 3u);
}

TEST(ReferenceDatabase, InvalidDescriptorsAreRejectedAndChangeNothing) {
  auto db = NewDatabase(4, 2);
  db->Add(Info("a"), Make(4, 2, {1}, {1, 1}));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const std::vector<std::pair<VladDescriptor, std::string>> bad = {
      {Make(5, 2, {1}, {1, 1}), "V=5 K=2, the database holds V=4 K=2"},
      {Make(4, 3, {1}, {1, 1, 1}), "V=4 K=3, the database holds V=4 K=2"},
      {Make(4, 2, {2, 1}, {1, 1, 1, 1}), "not strictly ascending"},
      {Make(4, 2, {1, 1}, {1, 1, 1, 1}), "not strictly ascending"},
      {Make(4, 2, {4}, {1, 1}), "out of range"},
      {Make(4, 2, {-1}, {1, 1}), "out of range"},
      {Make(4, 2, {1}, {1, 1, 1}), "3 values for 1 words"},
      {Make(4, 2, {1, 2}, {1, 1, nan, 1}), "non-finite value at index 2"},
      {Make(4, 2, {1}, {inf, 1}), "non-finite"},
  };
  for (const auto& [d, message] : bad) {
    EXPECT_VPR_ERROR(db->Add(Info("a"), d), "add", message);
    EXPECT_VPR_ERROR(db->Restore(Info("a"), d), message);
    EXPECT_VPR_ERROR(db->Search(d, TopK(1)), "query", message);
  }
  ReferenceInfo long_source = Info(std::string(kMaxSourceLength + 1, 's'));
  EXPECT_VPR_ERROR(db->Add(long_source, Make(4, 2, {1}, {1, 1})), "source name", "exceeds the limit");
  ReferenceInfo long_metadata = Info("a");
  long_metadata.metadata.assign(kMaxMetadataLength + 1, 'm');
  EXPECT_VPR_ERROR(db->Add(long_metadata, Make(4, 2, {1}, {1, 1})), "metadata", "exceeds the limit");
  EXPECT_VPR_ERROR(db->Search(Make(4, 2, {1}, {1, 1}), TopK(0)), "k must be at least 1");
  EXPECT_EQ(db->size(), 1u);
  EXPECT_EQ(db->next_id(), 2u);
  EXPECT_EQ(db->Ids(), (std::vector<ReferenceId>{1}));
  EXPECT_EQ(IdsOf(db->Search(Make(4, 2, {1}, {1, 0}), TopK(5))), (std::vector<ReferenceId>{1}));
}

TEST(ReferenceDatabase, OptionsAreChecked) {
  DatabaseOptions options;
  options.V = 4, options.K = 2;
  EXPECT_VPR_ERROR(CreateDatabase(options), "vocabulary id is required");
  options.vocabulary_id = "v";
  options.V = 0;
  EXPECT_VPR_ERROR(CreateDatabase(options), "V must be");
  options.V = 4, options.K = -1;
  EXPECT_VPR_ERROR(CreateDatabase(options), "K must be");
  options.K = 2, options.threads = -2;
  EXPECT_VPR_ERROR(CreateDatabase(options), "threads");
  options.threads = 0;
  auto db = CreateDatabase(options);
  EXPECT_EQ(db->vocabulary_id(), "v");
  EXPECT_EQ(db->V(), 4);
  EXPECT_EQ(db->K(), 2);
}

TEST(ReferenceDatabase, InfoDescriptorAndIdsReadBack) {
  std::mt19937 rng(3);
  auto db = NewDatabase(16, 5);
  const VladDescriptor d = RandomDescriptor(rng, 16, 5, 4);
  ReferenceInfo info = Info("robot-2", -7);
  info.id = 999;  // ignored by Add
  info.stamp_ns = 1700000000123456789;
  info.metadata = std::string("pose\0x=1", 8);
  db->Add(Info("x"), RandomDescriptor(rng, 16, 5, 3));
  const ReferenceId id = db->Add(info, d);
  EXPECT_EQ(id, 2u);
  ReferenceInfo got;
  ASSERT_TRUE(db->GetInfo(id, &got));
  EXPECT_EQ(got.id, 2u);
  EXPECT_EQ(got.source, "robot-2");
  EXPECT_EQ(got.frame, -7);
  EXPECT_EQ(got.stamp_ns, 1700000000123456789);
  EXPECT_EQ(got.metadata, info.metadata);
  VladDescriptor back;
  ASSERT_TRUE(db->GetDescriptor(id, &back));
  EXPECT_EQ(back.V, 16);
  EXPECT_EQ(back.K, 5);
  EXPECT_EQ(back.words, d.words);
  EXPECT_EQ(back.values, d.values);
  EXPECT_FALSE(db->GetInfo(3, &got));
  EXPECT_FALSE(db->GetDescriptor(0, &back));
  EXPECT_EQ(db->Ids(), (std::vector<ReferenceId>{1, 2}));
}

TEST(ReferenceDatabase, RestoreKeepsIdsAndAdvancesNextId) {
  auto db = NewDatabase(4, 1);
  ReferenceInfo info = Info("a");
  info.id = 40;
  db->Restore(info, Make(4, 1, {0}, {1}));
  info.id = 7;
  db->Restore(info, Make(4, 1, {0}, {3}));
  EXPECT_EQ(db->next_id(), 41u);
  EXPECT_VPR_ERROR(db->Restore(info, Make(4, 1, {1}, {1})), "reference id 7 is already present");
  info.id = 0;
  EXPECT_VPR_ERROR(db->Restore(info, Make(4, 1, {1}, {1})), "invalid reference id 0");
  EXPECT_EQ(db->size(), 2u);
  EXPECT_EQ(db->Ids(), (std::vector<ReferenceId>{7, 40}));
  EXPECT_EQ(db->Add(Info("a"), Make(4, 1, {0}, {2})), 41u);
  db->RaiseNextId(100);
  db->RaiseNextId(50);  // never lowers
  EXPECT_EQ(db->next_id(), 100u);
  EXPECT_EQ(db->Add(Info("a"), Make(4, 1, {0}, {0.5f})), 100u);
  // Restored out of id order, search still ranks by score then id.
  EXPECT_EQ(IdsOf(db->Search(Make(4, 1, {0}, {1}), TopK(4))), (std::vector<ReferenceId>{7, 41, 40, 100}));
}

}  // namespace
}  // namespace vpr
