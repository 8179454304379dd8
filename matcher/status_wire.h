// The matcher's state -> the wire's vpr_msgs::msg::MatcherStatus, published every status period.
#pragma once

#include <cstdint>
#include <string>

#include "MatcherStatus.h"
#include "latency_stats.h"
#include "request_handler.h"

namespace vpr::matcher {

struct StatusSnapshot {
  std::string matcher_id;
  std::string participant;        // GUID prefix of the matcher's participant, hex
  uint64_t uptime_ms = 0;
  VocabularyIdentity vocabulary;
  uint64_t database_size = 0;
  RequestCounters counters;
  uint64_t oversized_samples = 0;  // dropped by Fast DDS for exceeding their type's maximum (middleware_log.h)
  uint64_t refused_participants = 0;  // refused by DDS-Security authentication (dds::Participant); 0 unsecured
  uint64_t journal_bytes = 0;      // 0 without --database
  LatencyPercentiles latency;      // over the recent descriptors (queries and enrolments)
  ShardIdentity shard;
};

// refused_samples = counters.refused_samples + oversized_samples.
vpr_msgs::msg::MatcherStatus ToWire(const StatusSnapshot& snapshot);

}  // namespace vpr::matcher
