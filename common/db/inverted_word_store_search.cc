// InvertedWordStore's query path: scoring every reference by blocks, then filtering and top-k.
#include <opencv2/core/utility.hpp>

#include <algorithm>

#include "db/inverted_word_store.h"
#include "db/top_k.h"

namespace vpr {

namespace {

// Below this many floats of rows per thread a search stays on the calling thread: the pool's
// dispatch (tens of microseconds) would cost more than it saves. 128 Ki floats is ~340 rows of
// K=384, ~30 us of scanning.
constexpr size_t kMinFloatsPerThread = size_t{1} << 17;

}  // namespace

std::vector<float> InvertedWordStore::ScoreAllSlots(const VladDescriptor& query) const {
  const size_t n_words = query.words.size();
  const size_t K = static_cast<size_t>(options_.K);
  // The query's rows to score, concatenated over its words: word i's rows are [first[i], first[i+1]).
  std::vector<size_t> first(n_words + 1, 0);
  for (size_t i = 0; i < n_words; ++i) first[i + 1] = first[i] + blocks_[query.words[i]].rows();
  const size_t total_rows = first[n_words];

  // Pass 1, parallel: one dot product per row into row_scores. Threads own disjoint row ranges, so
  // they write disjoint memory, and each row's result does not depend on how the rows were split.
  std::vector<float> row_scores(total_rows);
  auto score_rows = [&](size_t begin, size_t end) {
    size_t i = static_cast<size_t>(std::upper_bound(first.begin(), first.end(), begin) - first.begin()) - 1;
    for (; begin < end; ++i) {
      const size_t stop = std::min(end, first[i + 1]);
      blocks_[query.words[i]].Dot(&query.values[i * K], begin - first[i], stop - first[i], &row_scores[begin]);
      begin = stop;
    }
  };
  const size_t useful = std::max<size_t>(1, total_rows * K / kMinFloatsPerThread);
  const int threads = static_cast<int>(std::min<size_t>(threads_, useful));
  if (threads <= 1) {
    score_rows(0, total_rows);
  } else {
    cv::parallel_for_(
        cv::Range(0, threads),
        [&](const cv::Range& range) {
          for (int t = range.start; t < range.end; ++t)
            score_rows(total_rows * t / threads, total_rows * (t + 1) / threads);
        },
        threads);
  }

  // Pass 2, serial and cheap (one add per row): sum per reference in ascending word order, the
  // same order whatever the thread count.
  std::vector<float> scores(slots_.size(), 0.f);
  for (size_t i = 0; i < n_words; ++i) {
    const WordBlock& block = blocks_[query.words[i]];
    for (size_t r = 0; r < block.rows(); ++r) scores[block.slot(r)] += row_scores[first[i] + r];
  }
  return scores;
}

std::vector<Match> InvertedWordStore::Search(const VladDescriptor& query, const SearchParams& params) const {
  params.Check();
  CheckDescriptor(query, "query");
  std::shared_lock<WriterPriorityMutex> lock(mutex_);
  const std::vector<float> scores = ScoreAllSlots(query);
  const std::vector<char> allowed = sources_.Allowed(params);
  const SourceIndex own = params.recent.active() ? sources_.Find(params.recent.source) : SourceIndex{-1};
  // Every eligible reference is a candidate, those sharing no word with the query too (score 0
  // still outranks a negative dot product).
  std::vector<Match> candidates;
  candidates.reserve(slot_of_id_.size());
  for (SlotIndex s = 0; s < slots_.size(); ++s) {
    const SourceIndex source = slot_source_[s];
    if (source == kDeadSource || !allowed[source]) continue;
    if (source == own && params.recent.Excludes(slots_[s].info.frame, slots_[s].info.stamp_ns)) continue;
    candidates.push_back(Match{slots_[s].info.id, scores[s]});
  }
  return SelectTopK(std::move(candidates), params.k);
}

}  // namespace vpr
