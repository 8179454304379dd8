// InvertedWordStore's query path: scoring every reference by blocks, then filtering and top-k, and
// for SearchAndScoreAll the same scores grouped into per-source rows.
#include <opencv2/core/utility.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "db/inverted_word_store.h"
#include "db/top_k.h"
#include "util/check.h"

namespace vpr {

namespace {

// Below this many floats of rows per thread a search stays on the calling thread: the pool's
// dispatch (tens of microseconds) would cost more than it saves. 128 Ki floats is ~340 rows of
// K=384, ~30 us of scanning.
constexpr size_t kMinFloatsPerThread = size_t{1} << 17;

constexpr float kNotScored = std::numeric_limits<float>::quiet_NaN();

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
  return SearchImpl(query, params, nullptr);
}

std::vector<Match> InvertedWordStore::SearchAndScoreAll(const VladDescriptor& query, const SearchParams& params,
                                                        ScoresBySource* all) const {
  VPR_CHECK(all != nullptr, "reference database: SearchAndScoreAll needs somewhere to put the scores");
  return SearchImpl(query, params, all);
}

std::vector<Match> InvertedWordStore::SearchImpl(const VladDescriptor& query, const SearchParams& params,
                                                 ScoresBySource* all) const {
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
  // negative dot product). With `all`, an ineligible slot's score is overwritten with NaN, so the
  // rows below take exactly the scores the top k was chosen from.
  std::vector<float> scores(slots_.size(), 0.f);
  auto search_range = [&](SlotIndex first, SlotIndex last, TopKCollector* top) {
    ScoreSlots(query, first, last, scores.data());
    for (SlotIndex s = first; s < last; ++s) {
      const SourceIndex source = slot_keys_[s].source;
      const bool eligible = source != kDeadSource && allowed[source] &&
                            !(source == own && params.recent.Excludes(slot_keys_[s].frame, slots_[s].info.stamp_ns));
      if (eligible) {
        top->Offer(Match{slot_keys_[s].id, scores[s]});
      } else if (all) {
        scores[s] = kNotScored;
      }
    }
  };
  const size_t useful = std::max<size_t>(1, total_rows * options_.K / kMinFloatsPerThread);
  const int threads = static_cast<int>(std::min<size_t>(threads_, useful));
  const auto slots = static_cast<SlotIndex>(slots_.size());
  std::vector<Match> best;
  if (threads <= 1) {
    TopKCollector top(params.k);
    search_range(0, slots, &top);
    best = top.Take();
  } else {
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
    best = top.Take();
  }
  if (all) GroupBySource(scores, all);
  return best;
}

void InvertedWordStore::GroupBySource(const std::vector<float>& scores, ScoresBySource* all) const {
  // Two passes over the slots (the scores of every eligible one, NaN for the others): each source's
  // frame range, then the cells. O(slots + cells), on the calling thread: at 10k references this is
  // a few tens of microseconds beside the scoring (vpr_bench_decision).
  all->rows.clear();
  all->ids.clear();
  all->skipped_sources.clear();
  struct Range {
    int64_t first = std::numeric_limits<int64_t>::max();
    int64_t last = std::numeric_limits<int64_t>::min();
    int row = -1;  // index into all->rows, -1: none (no eligible reference, or skipped)
  };
  std::vector<Range> ranges(sources_.size());
  for (SlotIndex s = 0; s < scores.size(); ++s) {
    if (std::isnan(scores[s])) continue;
    Range& r = ranges[static_cast<size_t>(slot_keys_[s].source)];
    r.first = std::min(r.first, slot_keys_[s].frame);
    r.last = std::max(r.last, slot_keys_[s].frame);
  }
  for (size_t i = 0; i < ranges.size(); ++i) {
    Range& r = ranges[i];
    if (r.first > r.last) continue;
    // In unsigned arithmetic: frames may be any int64, and last - first can overflow int64.
    const uint64_t span = static_cast<uint64_t>(r.last) - static_cast<uint64_t>(r.first) + 1;
    const std::string& name = sources_.Name(static_cast<SourceIndex>(i));
    if (span == 0 || span > static_cast<uint64_t>(kMaxScoreRowFrames)) {
      all->skipped_sources.push_back(name);
      continue;
    }
    r.row = static_cast<int>(all->rows.size());
    all->rows.push_back(SourceScores{name, r.first, std::vector<float>(span, kNotScored)});
    all->ids.emplace_back(span, ReferenceId{0});
  }
  for (SlotIndex s = 0; s < scores.size(); ++s) {
    const float score = scores[s];
    if (std::isnan(score)) continue;
    const Range& r = ranges[static_cast<size_t>(slot_keys_[s].source)];
    if (r.row < 0) continue;
    const size_t cell = static_cast<size_t>(static_cast<uint64_t>(slot_keys_[s].frame) - static_cast<uint64_t>(r.first));
    float& kept = all->rows[r.row].scores[cell];
    ReferenceId& kept_id = all->ids[r.row][cell];
    const ReferenceId id = slot_keys_[s].id;
    if (kept_id == 0 || score > kept || (score == kept && id < kept_id)) {
      kept = score;
      kept_id = id;
    }
  }
}

}  // namespace vpr
