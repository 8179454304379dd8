// The reference database under threads (common/db/inverted_word_store.h): a search split over
// threads answers exactly like one on a single thread, and searches running while references are
// added each see one consistent state of the database.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <thread>

#include "db/db_test_support.h"
#include "db/reference_database.h"

namespace vpr {
namespace {

using testing::DenseDot;
using testing::IdsOf;
using testing::RandomDescriptor;
using testing::ScoreTolerance;
using testing::TopK;

// Big enough that a search with all words scans ~1 M floats and so really splits over 2 threads.
constexpr int kV = 16, kK = 384, kWords = 8;

std::unique_ptr<ReferenceDatabase> NewDatabase(int threads) {
  DatabaseOptions options;
  options.vocabulary_id = "vocab-test";
  options.V = kV;
  options.K = kK;
  options.threads = threads;
  return CreateDatabase(options);
}

ReferenceInfo Info() {
  ReferenceInfo info;
  info.source = "s";
  return info;
}

// A descriptor on every word: the query of these tests touches every block.
VladDescriptor FullQuery(std::mt19937& rng) { return RandomDescriptor(rng, kV, kK, kV); }

TEST(ReferenceDatabaseThreads, SplitSearchEqualsSingleThreaded) {
  std::mt19937 rng(11);
  auto one = NewDatabase(1), two = NewDatabase(2), three = NewDatabase(3);
  for (int i = 0; i < 400; ++i) {
    const VladDescriptor d = RandomDescriptor(rng, kV, kK, kWords);
    one->Add(Info(), d), two->Add(Info(), d), three->Add(Info(), d);
  }
  for (int q = 0; q < 3; ++q) {
    const VladDescriptor query = FullQuery(rng);
    const std::vector<Match> a = one->Search(query, TopK(400));
    for (const auto* db : {two.get(), three.get()}) {
      const std::vector<Match> b = db->Search(query, TopK(400));
      ASSERT_EQ(a.size(), b.size());
      for (size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(a[i].id, b[i].id) << "rank " << i;
        EXPECT_EQ(a[i].score, b[i].score) << "rank " << i;
      }
    }
  }
}

TEST(ReferenceDatabaseThreads, ConcurrentSearchesAndAddsSeeConsistentStates) {
  std::mt19937 rng(12);
  const VladDescriptor query = FullQuery(rng);
  constexpr int kBase = 300, kAdded = 60, kTop = 5;
  std::vector<VladDescriptor> refs;  // by id - 1: kBase enrolled first, then kAdded while searching
  for (int i = 0; i < kBase + kAdded; ++i) {
    VladDescriptor d = RandomDescriptor(rng, kV, kK, kWords);
    // The added ones lean towards the query by varying amounts, so they keep entering the top k.
    if (i >= kBase) {
      const float lean = 0.05f * static_cast<float>(i % 13);
      for (size_t w = 0; w < d.words.size(); ++w)
        for (int k = 0; k < kK; ++k) d.values[w * kK + k] += lean * query.values[d.words[w] * kK + k];
    }
    refs.push_back(std::move(d));
  }
  // The expected answer with the first m added references present, from dense double scores.
  std::vector<double> dense(refs.size()), sum_abs(refs.size());
  for (size_t i = 0; i < refs.size(); ++i) dense[i] = DenseDot(query, refs[i], &sum_abs[i]);
  std::vector<std::vector<ReferenceId>> expected(kAdded + 1);
  for (int m = 0; m <= kAdded; ++m) {
    std::vector<std::pair<double, ReferenceId>> order;
    for (int i = 0; i < kBase + m; ++i) order.push_back({-dense[i], static_cast<ReferenceId>(i + 1)});
    std::sort(order.begin(), order.end());
    ASSERT_GT(order[kTop].first - order[kTop - 1].first, 1e-2) << "a near tie at m=" << m << "; change the seed";
    for (int r = 0; r < kTop; ++r) expected[m].push_back(order[r].second);
  }
  ASSERT_NE(expected[0], expected[kAdded]) << "the adds must change the answer for this test to mean anything";

  auto db = NewDatabase(2);
  for (int i = 0; i < kBase; ++i) db->Add(Info(), refs[i]);
  std::atomic<int> started{0}, finished{0};
  std::atomic<bool> failed{false};
  std::thread adder([&] {
    for (int i = 0; i < kAdded; ++i) {
      started.store(i + 1);
      if (db->Add(Info(), refs[kBase + i]) != static_cast<ReferenceId>(kBase + i + 1)) failed.store(true);
      finished.store(i + 1);
    }
  });
  auto searcher = [&](int* searches) {
    while (finished.load() < kAdded || *searches < 20) {
      const int lo = finished.load();
      const std::vector<Match> got = db->Search(query, TopK(kTop));
      const int hi = started.load();
      bool consistent = false;
      for (int m = lo; m <= hi && !consistent; ++m) consistent = IdsOf(got) == expected[m];
      for (const Match& match : got)
        consistent = consistent && std::abs(match.score - dense[match.id - 1]) <= ScoreTolerance(sum_abs[match.id - 1]);
      if (!consistent) failed.store(true);
      ++*searches;
    }
  };
  int searches_a = 0, searches_b = 0;
  std::thread a(searcher, &searches_a), b(searcher, &searches_b);
  adder.join();
  a.join();
  b.join();
  EXPECT_FALSE(failed.load()) << "a search returned an answer of no state the database passed through";
  EXPECT_EQ(db->size(), static_cast<size_t>(kBase + kAdded));
  EXPECT_EQ(IdsOf(db->Search(query, TopK(kTop))), expected[kAdded]);
  EXPECT_GE(searches_a + searches_b, 40);
}

}  // namespace
}  // namespace vpr
