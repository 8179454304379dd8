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

void InvertedWordStore::ScoreSlots(const VladDescriptor& query, SlotIndex first, SlotIndex last,
                                   float* scores) const {
  const size_t K = static_cast<size_t>(options_.K);
  for (size_t i = 0; i < query.words.size(); ++i) {
    const WordBlock& block = blocks_[query.words[i]];
    const size_t begin = first == 0 ? 0 : block.LowerRow(first);
    const size_t end = last == slots_.size() ? block.rows() : block.LowerRow(last);
    block.AddDots(&query.values[i * K], begin, end, scores);
  }
}

std::vector<Match> InvertedWordStore::Search(const VladDescriptor& query, const SearchParams& params) const {
  params.Check();
  CheckDescriptor(query, "query");
  std::shared_lock<WriterPriorityMutex> lock(mutex_);
  const std::vector<char> allowed = sources_.Allowed(params);
  const SourceIndex own = params.recent.active() ? sources_.Find(params.recent.source) : SourceIndex{-1};
  size_t total_rows = 0;
  for (WordId u : query.words) total_rows += blocks_[u].rows();

  // Threads own disjoint slot ranges: each scores its slots over every query word (rows are in
  // slot order, so a range is found in each block by binary search) and keeps its own top k of the
  // eligible ones; the ranges' top-k lists merge exactly. Every slot sums its words in ascending
  // word order whatever the split, so results are identical with 1 or N threads. Every eligible
  // reference is a candidate, those sharing no word with the query too (score 0 still outranks a
  // negative dot product).
  std::vector<float> scores(slots_.size(), 0.f);
  auto search_range = [&](SlotIndex first, SlotIndex last, TopKCollector* top) {
    ScoreSlots(query, first, last, scores.data());
    for (SlotIndex s = first; s < last; ++s) {
      const SourceIndex source = slot_keys_[s].source;
      if (source == kDeadSource || !allowed[source]) continue;
      if (source == own && params.recent.Excludes(slots_[s].info.frame, slots_[s].info.stamp_ns)) continue;
      top->Offer(Match{slot_keys_[s].id, scores[s]});
    }
  };
  const size_t useful = std::max<size_t>(1, total_rows * options_.K / kMinFloatsPerThread);
  const int threads = static_cast<int>(std::min<size_t>(threads_, useful));
  const auto slots = static_cast<SlotIndex>(slots_.size());
  if (threads <= 1) {
    TopKCollector top(params.k);
    search_range(0, slots, &top);
    return top.Take();
  }
  std::vector<TopKCollector> parts(static_cast<size_t>(threads), TopKCollector(params.k));
  cv::parallel_for_(
      cv::Range(0, threads),
      [&](const cv::Range& range) {
        for (int t = range.start; t < range.end; ++t)
          search_range(static_cast<SlotIndex>(uint64_t{slots} * t / threads),
                       static_cast<SlotIndex>(uint64_t{slots} * (t + 1) / threads), &parts[t]);
      },
      threads);
  TopKCollector top(params.k);
  for (TopKCollector& part : parts)
    for (const Match& m : part.Take()) top.Offer(m);
  return top.Take();
}

}  // namespace vpr
