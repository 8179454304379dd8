// vpr-matcher's decision flags (issue 12): re-ranking, margin, sequence matching and the known-place
// decision, bound to DeciderOptions in one place (the block to port when the flags move to CLI11).
// The defaults are DeciderOptions' and those below; docs/dds.md ("Decisions") says why.
#pragma once

#include <string>

#include "decision/query_decider.h"
#include "shard_identity.h"
#include "util/flags.h"

namespace vpr::matcher {

// The flags' names (for Flags::AllowOnly, null-terminated) and their lines of --help.
extern const char* const kDecisionFlagNames[];
extern const char* kDecisionFlagsHelp;

// The matcher's sequence length when --sequence is not given: L = 10 unsharded, off on a shard (a
// source's frames are spread over the shards, so no shard sees a whole sequence).
constexpr int kDefaultSequenceLength = 10;

// The threshold `--decide-on V` takes when --threshold is not given: each variable's threshold at
// precision 0.99 on the pairing the defaults were chosen on (docs/results.md, day_left ->
// night_right, shipped vocabulary seed); cosine keeps the matcher's earlier default 0.1.
float DefaultThreshold(DecisionVariable variable);

// Reads the decision flags into `options` (starting from their defaults) and checks them; throws
// vpr::Error naming the flag. `shard`: a sharded matcher refuses --sequence L > 0.
DeciderOptions DecisionOptionsFromFlags(const Flags& flags, const ShardIdentity& shard);

// "re-ranking the 10 best by cosine (tolerance 2, weight 1), margin window 3, sequences of 10, known
// place when margin >= 0.0852": the start-up log's line.
std::string DescribeDecisions(const DeciderOptions& options);

}  // namespace vpr::matcher
