// Sequence matching per query source (issue 12, section 3; the idea of SeqSLAM, Milford & Wyeth 2012,
// made causal): the last L queries of one source are matched against reference sequences along
// straight lines in the (query frame, reference frame) plane, within one reference source, over a
// range of relative speeds. One SequenceMatcher follows one query stream: push each query's scores,
// get the sequence result. `vpr eval --sequence L` drives it over a traverse, and a matcher keeps one
// per query source, so offline and service numbers are identical by construction.
//
// The line ending at reference frame r of source s for speed v visits, for each query j of the
// sequence (frame q_j; the current query has frame q), reference frame r - round(v * (q - q_j))
// (round half up). Its score is the mean of the query's scores at the points where s holds a
// reference; a line is scored when at least half its points (rounded up) have one, the end point
// always (end frames are the references of the current query's scores). Each end frame keeps its
// best line over the speeds (ties: the slower speed). The result is the best end frame over all
// sources (ties: the earlier source in the current query's list, then the lower frame), with the
// margin of the sequence scores: the best minus the best end frame outside its neighbourhood (same
// source within +-W frames; other sources are outside; 0 when there is none, as decision/margin.h).
#pragma once

#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "db/source_scores.h"  // SourceScores: one query's scores against one reference source

namespace vpr {

struct SequenceOptions {
  int length = 10;              // L: queries per sequence, the current one included (>= 1)
  float min_speed = 0.8f;       // slowest line, reference frames per query frame (> 0)
  float max_speed = 1.25f;      // fastest line (>= min_speed)
  float speed_step = 0.05f;     // speeds tried: min_speed, min_speed + step, ... up to max_speed (> 0)
  int64_t max_frame_gap = 5;    // a query frame more than this after the previous one restarts (>= 1)
  int64_t max_time_gap_ns = 0;  // > 0: a query stamped more than this after the previous one restarts
  int margin_window = 3;        // W of the sequence margin's neighbourhood (>= 0)
  int top_k = 10;               // best end frames reported in SequenceResult::top (>= 1)
  void Check() const;
  // The speeds tried, ascending.
  std::vector<double> Speeds() const;
};

// "MIN:MAX" or "MIN:MAX:STEP" (`--sequence-speeds`) into the options' speeds (checked later by
// Check); throws vpr::Error naming the text and the part that is not a number.
void ParseSpeedRange(const std::string& text, SequenceOptions* options);

// A scored end frame: the reference the sequence ends at.
struct SequenceMatch {
  std::string source;
  int64_t frame = 0;
  float score = 0.f;  // the line's mean score
  float speed = 0.f;  // the line's speed
};

struct SequenceResult {
  bool valid = false;               // some line was scored (false: no reference, or none reachable)
  SequenceMatch best;               // valid only
  float margin = 0.f;               // best.score minus the best score outside best's neighbourhood
  int length = 0;                   // queries the sequence used (< L while the stream fills after a restart)
  bool restarted = false;           // this query began a new sequence (first query, or after a gap)
  std::vector<SequenceMatch> top;   // the best end frames, best first, at most top_k
};

// Not thread-safe: one object per query stream, pushed from one thread at a time.
class SequenceMatcher {
 public:
  explicit SequenceMatcher(SequenceOptions options = {});

  // The current query (its frame, capture stamp in ns or 0, its scores per reference source) and the
  // sequence of it and the queries before it. A frame not after the previous one, or beyond the
  // frame or time gap, restarts the sequence with this query. Throws (and keeps the history as it
  // was) on a source listed twice.
  SequenceResult Push(int64_t frame, int64_t stamp_ns, std::vector<SourceScores> scores);
  // Forgets the stream (the next push restarts).
  void Reset() { history_.clear(); }

  const SequenceOptions& options() const { return options_; }

 private:
  struct Query {
    int64_t frame = 0;
    int64_t stamp_ns = 0;
    std::vector<SourceScores> scores;
  };
  SequenceOptions options_;
  std::vector<double> speeds_;
  std::deque<Query> history_;  // oldest first, the current query last, at most L
};

}  // namespace vpr
