// The matcher's state -> the wire's vpr::msg::MatcherStatus, published every status period.
#pragma once

#include <cstdint>
#include <string>

#include "MatcherStatus.h"
#include "latency_stats.h"
#include "request_handler.h"

namespace vpr::matcher {

struct StatusSnapshot {
  std::string matcher_id;
  uint64_t uptime_ms = 0;
  VocabularyIdentity vocabulary;
  uint64_t database_size = 0;
  RequestCounters counters;
  LatencyPercentiles latency;  // over the recent descriptors (queries and enrolments)
  ShardIdentity shard;
};

vpr::msg::MatcherStatus ToWire(const StatusSnapshot& snapshot);

}  // namespace vpr::matcher
