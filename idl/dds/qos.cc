#include "dds/qos.h"

namespace vpr::dds {

namespace fdds = eprosima::fastdds::dds;

fdds::DataWriterQos ReliableWriterQos() {
  fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  q.reliability().max_blocking_time = eprosima::fastrtps::Duration_t(10, 0);
  q.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
  q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  // Samples are ~100 KB or less; realloc keeps memory proportional to what is in flight.
  q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  q.resource_limits().max_samples = 5000;
  q.resource_limits().max_instances = 1;
  q.resource_limits().max_samples_per_instance = 5000;
  q.resource_limits().allocated_samples = 100;
  // Fast acknowledgement so a KEEP_ALL history drains quickly under bursts.
  q.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 100000000);
  return q;
}

fdds::DataReaderQos ReliableReaderQos() {
  fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  q.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
  q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  q.resource_limits().max_samples = 5000;
  q.resource_limits().max_instances = 1;
  q.resource_limits().max_samples_per_instance = 5000;
  q.resource_limits().allocated_samples = 100;
  return q;
}

fdds::DataWriterQos StatusWriterQos() {
  fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = 1;
  q.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  return q;
}

fdds::DataReaderQos StatusReaderQos() {
  fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = 1;
  q.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  return q;
}

fdds::DataReaderQos ImageReaderQos(int depth) {
  fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
  q.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = depth;
  q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  return q;
}

fdds::DataWriterQos ImageWriterQos(bool reliable, int depth) {
  fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
  q.reliability().kind = reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = depth;
  q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  return q;
}

}  // namespace vpr::dds
