// The QoS of each vpr topic, chosen once here (docs/dds.md gives the reasons). Every reader's
// history is bounded explicitly: the memory a reader can hold is its max_samples x the most one
// sample of its type may be (docs/dds.md "Bounds"). Data sharing is off: with bounded types Fast DDS
// 2.9 would otherwise map segments of max_samples x the maximum sample size for every same-host pair.
#pragma once

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

namespace vpr::dds {

// Most samples each reader keeps before taking (history max_samples).
constexpr int kEnrolmentReaderSamples = 128;  // the matcher journals up to 128 enrolments with one write
constexpr int kQueryReaderSamples = 64;       // queries wait for a worker in the matcher's own queue
constexpr int kCommandReaderSamples = 16;
constexpr int kAnswerReaderSamples = 64;      // a client's receive thread takes answers as they come
constexpr int kStatusReaderSamples = 256;     // every matcher's (or extractor's) latest status
// Requests and answers written before they are acknowledged (history max_samples of a writer; a
// full history blocks write() up to max_blocking_time, 10 s).
constexpr int kWriterSamples = 5000;

// Requests and answers: RELIABLE + KEEP_ALL, volatile. Nothing is dropped; a writer whose reader
// falls behind blocks (up to max_blocking_time) instead of overwriting.
eprosima::fastdds::dds::DataWriterQos ReliableWriterQos();
eprosima::fastdds::dds::DataReaderQos ReliableReaderQos(int max_samples);

// Status (matcher and extractor): RELIABLE, KEEP_LAST, TRANSIENT_LOCAL: a late `vpr status` sees the
// latest at once. Writers keep 1; readers `depth` (unkeyed topics: the latest of several publishers
// reaching a late joiner together must not overwrite each other).
eprosima::fastdds::dds::DataWriterQos StatusWriterQos();
eprosima::fastdds::dds::DataReaderQos StatusReaderQos(int depth = 1);

// Camera images: BEST_EFFORT, KEEP_LAST `depth`, volatile: ROS 2's sensor-data profile. A best-effort
// reader matches both best-effort and reliable camera writers.
eprosima::fastdds::dds::DataReaderQos ImageReaderQos(int depth = 10);
// For the project's own test/bench camera publishers.
eprosima::fastdds::dds::DataWriterQos ImageWriterQos(bool reliable, int depth = 10);

}  // namespace vpr::dds
