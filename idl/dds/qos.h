// The QoS of each vpr topic, chosen once here (docs/dds.md gives the reasons).
#pragma once

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

namespace vpr::dds {

// Descriptors, answers, commands: RELIABLE + KEEP_ALL, volatile. Nothing is dropped; a writer whose
// reader falls behind blocks (up to max_blocking_time) instead of overwriting.
eprosima::fastdds::dds::DataWriterQos ReliableWriterQos();
eprosima::fastdds::dds::DataReaderQos ReliableReaderQos();

// Matcher status: RELIABLE, KEEP_LAST 1, TRANSIENT_LOCAL: a late `vpr status` sees the latest at once.
eprosima::fastdds::dds::DataWriterQos StatusWriterQos();
eprosima::fastdds::dds::DataReaderQos StatusReaderQos();

// Camera images: BEST_EFFORT, KEEP_LAST `depth`, volatile: ROS 2's sensor-data profile. A best-effort
// reader matches both best-effort and reliable camera writers.
eprosima::fastdds::dds::DataReaderQos ImageReaderQos(int depth = 10);
// For the project's own test/bench camera publishers.
eprosima::fastdds::dds::DataWriterQos ImageWriterQos(bool reliable, int depth = 10);

}  // namespace vpr::dds
