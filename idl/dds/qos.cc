#include "dds/qos.h"

#include <algorithm>

namespace vpr::dds {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::Duration_t;

namespace {

// Slots allocated up front (each of the type's maximum size for a bounded reader: address space,
// touched only as samples arrive); the history grows to max_samples on demand.
constexpr int kPreallocatedSamples = 4;

// The policies every vpr endpoint sets, on a writer's or a reader's QoS alike (same member names).
template <typename Qos>
Qos Make(Qos q, fdds::ReliabilityQosPolicyKind reliability, fdds::HistoryQosPolicyKind history, int depth,
         fdds::DurabilityQosPolicyKind durability, int max_samples) {
  q.reliability().kind = reliability;
  q.history().kind = history;
  if (history == fdds::KEEP_LAST_HISTORY_QOS) q.history().depth = depth;
  q.durability().kind = durability;
  // Unbounded-size writers (WriterType) realloc each slot to its sample; bounded readers get fixed slots
  // (Fast DDS turns this policy into PREALLOCATED for bounded types), dropping larger samples.
  q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  q.resource_limits().max_samples = max_samples;
  q.resource_limits().max_instances = 1;  // unkeyed topics
  q.resource_limits().max_samples_per_instance = max_samples;
  q.resource_limits().allocated_samples = std::min(kPreallocatedSamples, max_samples);
  q.data_sharing().off();
  return q;
}

}  // namespace

fdds::DataWriterQos ReliableWriterQos() {
  fdds::DataWriterQos q = Make(fdds::DATAWRITER_QOS_DEFAULT, fdds::RELIABLE_RELIABILITY_QOS, fdds::KEEP_ALL_HISTORY_QOS,
                               0, fdds::VOLATILE_DURABILITY_QOS, kWriterSamples);
  q.reliability().max_blocking_time = Duration_t(10, 0);
  // Fast acknowledgement so a KEEP_ALL history drains quickly under bursts.
  q.reliable_writer_qos().times.heartbeatPeriod = Duration_t(0, 100000000);
  return q;
}

fdds::DataReaderQos ReliableReaderQos(int max_samples) {
  return Make(fdds::DATAREADER_QOS_DEFAULT, fdds::RELIABLE_RELIABILITY_QOS, fdds::KEEP_ALL_HISTORY_QOS, 0,
              fdds::VOLATILE_DURABILITY_QOS, max_samples);
}

fdds::DataWriterQos StatusWriterQos() {
  return Make(fdds::DATAWRITER_QOS_DEFAULT, fdds::RELIABLE_RELIABILITY_QOS, fdds::KEEP_LAST_HISTORY_QOS, 1,
              fdds::TRANSIENT_LOCAL_DURABILITY_QOS, 1);
}

fdds::DataReaderQos StatusReaderQos(int depth) {
  return Make(fdds::DATAREADER_QOS_DEFAULT, fdds::RELIABLE_RELIABILITY_QOS, fdds::KEEP_LAST_HISTORY_QOS, depth,
              fdds::TRANSIENT_LOCAL_DURABILITY_QOS, depth);
}

fdds::DataReaderQos ImageReaderQos(int depth) {
  return Make(fdds::DATAREADER_QOS_DEFAULT, fdds::BEST_EFFORT_RELIABILITY_QOS, fdds::KEEP_LAST_HISTORY_QOS, depth,
              fdds::VOLATILE_DURABILITY_QOS, depth);
}

fdds::DataWriterQos ImageWriterQos(bool reliable, int depth) {
  return Make(fdds::DATAWRITER_QOS_DEFAULT,
              reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS,
              fdds::KEEP_LAST_HISTORY_QOS, depth, fdds::VOLATILE_DURABILITY_QOS, depth);
}

}  // namespace vpr::dds
