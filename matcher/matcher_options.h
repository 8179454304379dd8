// Settings of one vpr-matcher process; matcher_flags.cc binds the command line (and --config FILE)
// to these fields, so the defaults live here only.
#pragma once

#include <string>

#include "dds/participant.h"
#include "decision/query_decider.h"
#include "metrics/metrics_endpoint.h"
#include "shard_identity.h"

namespace vpr::matcher {

struct MatcherOptions {
  std::string vocabulary_path;      // --vocab: vocabulary file (required); fixes the vocabulary id, V and K
  std::string database_path;        // --database: snapshot loaded at start if present, saved on "save" and exit; empty = memory only
  bool salvage = false;             // --salvage: keep the intact records of a journal damaged in the middle (a copy is kept)
  dds::DdsOptions dds;              // --domain, --dds-profiles, --dds-profile (default "loopback"), --security
  std::string matcher_id = "vpr-matcher";  // --id: names this matcher in answers and status
  int top_k = 10;                   // --top-k: matches per query when the query asks for 0
  // --rerank, --rerank-tolerance, --rerank-weight, --margin-window, --sequence*, --decide-on, --threshold:
  // how every query is decided (decision_flags.h binds them; known place = variable >= threshold).
  DeciderOptions decision;
  int status_period_ms = 1000;      // --status-period-ms: MatcherStatus publication period
  int threads = 2;                  // --threads: query worker threads (enrolments are serialised apart)
  int search_threads = 1;           // --search-threads: threads one search may use (0 = all cores)
  bool half_precision = false;      // --half-precision: rows stored in binary16 (half the memory; docs/scoring.md)
  int latency_window = 1000;        // --latency-window: requests the status percentiles are taken over
  ShardIdentity shard;              // --shards, --shard-index: which part of the references this matcher holds
  MetricsOptions metrics;           // --metrics-port, --metrics-bind: the Prometheus endpoint (off by default)

  // Throws vpr::Error naming the first bad field as its flag.
  void Check() const;
};

}  // namespace vpr::matcher
