# Published by each vpr-matcher every --status-period-ms on /vpr/matcher_status (transient local).
# Same layout as idl/vpr_msgs/msg/MatcherStatus.idl.
uint32 wire_version               # this layout: 1
string<=128 matcher_id
uint64 uptime_ms
string<=16 vocabulary_id
uint32 num_words
uint32 dim
uint64 database_size
uint64 queries
uint64 enrolments
uint64 rejected
float32 latency_p50_ms
float32 latency_p90_ms
float32 latency_p99_ms
uint32 shard_index
uint32 shard_count
uint64 not_mine
string<=64 participant            # GUID prefix of the matcher's DDS participant, hex
uint64 refused_participants
uint64 refused_samples
uint64 duplicates
uint64 journal_bytes
