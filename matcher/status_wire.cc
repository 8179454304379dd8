#include "status_wire.h"

#include "dds/wire_version.h"

namespace vpr::matcher {

vpr_msgs::msg::MatcherStatus ToWire(const StatusSnapshot& s) {
  vpr_msgs::msg::MatcherStatus m;
  m.wire_version(dds::kWireVersion);
  m.matcher_id(s.matcher_id);
  m.uptime_ms(s.uptime_ms);
  m.vocabulary_id(s.vocabulary.id);
  m.num_words(static_cast<uint32_t>(s.vocabulary.V));
  m.dim(static_cast<uint32_t>(s.vocabulary.K));
  m.database_size(s.database_size);
  m.queries(s.counters.queries);
  m.enrolments(s.counters.enrolments);
  m.rejected(s.counters.rejected);
  m.latency_p50_ms(s.latency.p50_ms);
  m.latency_p90_ms(s.latency.p90_ms);
  m.latency_p99_ms(s.latency.p99_ms);
  m.shard_index(s.shard.index);
  m.shard_count(s.shard.count);
  m.not_mine(s.counters.not_mine);
  m.participant(s.participant);
  m.refused_participants(s.refused_participants);
  m.refused_samples(s.counters.refused_samples + s.oversized_samples);
  m.duplicates(s.counters.duplicates);
  m.journal_bytes(s.journal_bytes);
  return m;
}

}  // namespace vpr::matcher
