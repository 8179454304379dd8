#include "status_wire.h"

namespace vpr::matcher {

vpr::msg::MatcherStatus ToWire(const StatusSnapshot& s) {
  vpr::msg::MatcherStatus m;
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
  return m;
}

}  // namespace vpr::matcher
