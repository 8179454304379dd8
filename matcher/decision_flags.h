// vpr-matcher's decision flags (issue 12): re-ranking, margin, sequence matching and the known-place
// decision, bound to DeciderOptions in one place. Some defaults depend on other flags (--sequence and
// --decide-on on --shards, --threshold on --decide-on), so the flags bind to DecisionFlags first and
// DecisionOptionsFrom resolves them once the whole command line is parsed. The defaults are
// DeciderOptions' and those below; docs/dds.md ("Decisions") says why.
#pragma once

#include <CLI/CLI.hpp>
#include <cmath>
#include <limits>
#include <string>

#include "decision/query_decider.h"
#include "shard_identity.h"

namespace vpr::matcher {

// The matcher's sequence length when --sequence is not given: L = 10 unsharded, off on a shard (a
// source's frames are spread over the shards, so no shard sees a whole sequence).
constexpr int kDefaultSequenceLength = 10;

// The threshold `--decide-on V` takes when --threshold is not given: each variable's threshold at
// precision 0.99 on the pairing the defaults were chosen on (docs/results.md, day_left ->
// night_right, shipped vocabulary seed); cosine keeps the matcher's earlier default 0.1.
float DefaultThreshold(DecisionVariable variable);

// The decision flags as given; "unset" values take the defaults that depend on other flags.
struct DecisionFlags {
  int rerank = SingleImageOptions{}.candidates;        // --rerank K: the K best re-ranked; 0 = off
  float rerank_tolerance = SingleImageOptions{}.tolerance;  // --rerank-tolerance T (cells)
  float rerank_weight = SingleImageOptions{}.weight;   // --rerank-weight W
  int margin_window = MarginOptions{}.window;          // --margin-window W (frames)
  int sequence = -1;                                   // --sequence L; -1 = unset (10, off on a shard)
  std::string sequence_speeds;                         // --sequence-speeds MIN:MAX[:STEP]; empty = default
  int sequence_max_gap = static_cast<int>(SequenceOptions{}.max_frame_gap);  // --sequence-max-gap G
  std::string decide_on;                               // --decide-on V; empty = margin (sharded: reranked)
  float threshold = std::numeric_limits<float>::quiet_NaN();  // --threshold T; NaN = V's default
};

// Adds the flags above to `app` (group "Decisions"), bound to `flags`.
void AddDecisionFlags(CLI::App& app, DecisionFlags* flags);

// The DeciderOptions the flags ask for, checked; throws vpr::Error naming the flag. `shard`: a
// sharded matcher refuses --sequence L > 0 and decides on cosine or reranked only.
DeciderOptions DecisionOptionsFrom(const DecisionFlags& flags, const ShardIdentity& shard);

// "re-ranking the 10 best by cosine (tolerance 2, weight 1), margin window 3, sequences of 10, known
// place when margin >= 0.0852": the start-up log's line.
std::string DescribeDecisions(const DeciderOptions& options);

}  // namespace vpr::matcher
