#include "dds/qos.h"

namespace vpr::dds {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::Duration_t;

namespace {

// The policies every vpr endpoint sets, on a writer's or a reader's QoS alike (same member names).
template <typename Qos>
Qos Make(Qos q, fdds::ReliabilityQosPolicyKind reliability, fdds::HistoryQosPolicyKind history, int depth,
         fdds::DurabilityQosPolicyKind durability) {
  q.reliability().kind = reliability;
  q.history().kind = history;
  if (history == fdds::KEEP_LAST_HISTORY_QOS) q.history().depth = depth;
  q.durability().kind = durability;
  // Samples are ~100 KB or less (images a few MB); realloc keeps memory proportional to what is in flight.
  q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  return q;
}

// KEEP_ALL bounded generously: a burst of enrolments from a fleet fits without blocking.
template <typename Qos>
Qos WithKeepAllLimits(Qos q) {
  q.resource_limits().max_samples = 5000;
  q.resource_limits().max_instances = 1;
  q.resource_limits().max_samples_per_instance = 5000;
  q.resource_limits().allocated_samples = 100;
  return q;
}

}  // namespace

fdds::DataWriterQos ReliableWriterQos() {
  fdds::DataWriterQos q = WithKeepAllLimits(Make(fdds::DATAWRITER_QOS_DEFAULT, fdds::RELIABLE_RELIABILITY_QOS,
                                                 fdds::KEEP_ALL_HISTORY_QOS, 0, fdds::VOLATILE_DURABILITY_QOS));
  q.reliability().max_blocking_time = Duration_t(10, 0);
  // Fast acknowledgement so a KEEP_ALL history drains quickly under bursts.
  q.reliable_writer_qos().times.heartbeatPeriod = Duration_t(0, 100000000);
  return q;
}

fdds::DataReaderQos ReliableReaderQos() {
  return WithKeepAllLimits(Make(fdds::DATAREADER_QOS_DEFAULT, fdds::RELIABLE_RELIABILITY_QOS,
                                fdds::KEEP_ALL_HISTORY_QOS, 0, fdds::VOLATILE_DURABILITY_QOS));
}

fdds::DataWriterQos StatusWriterQos() {
  return Make(fdds::DATAWRITER_QOS_DEFAULT, fdds::RELIABLE_RELIABILITY_QOS, fdds::KEEP_LAST_HISTORY_QOS, 1,
              fdds::TRANSIENT_LOCAL_DURABILITY_QOS);
}

fdds::DataReaderQos StatusReaderQos() {
  return Make(fdds::DATAREADER_QOS_DEFAULT, fdds::RELIABLE_RELIABILITY_QOS, fdds::KEEP_LAST_HISTORY_QOS, 1,
              fdds::TRANSIENT_LOCAL_DURABILITY_QOS);
}

fdds::DataReaderQos ImageReaderQos(int depth) {
  return Make(fdds::DATAREADER_QOS_DEFAULT, fdds::BEST_EFFORT_RELIABILITY_QOS, fdds::KEEP_LAST_HISTORY_QOS, depth,
              fdds::VOLATILE_DURABILITY_QOS);
}

fdds::DataWriterQos ImageWriterQos(bool reliable, int depth) {
  return Make(fdds::DATAWRITER_QOS_DEFAULT,
              reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS,
              fdds::KEEP_LAST_HISTORY_QOS, depth, fdds::VOLATILE_DURABILITY_QOS);
}

}  // namespace vpr::dds
