// Wire adapter for the extractor's output: a frame's VladDescriptor to a vpr_msgs::msg::Descriptor
// (built by the client library's one builder, matcher/client/request_wire.h), enrolments on
// rt/vpr/enrolments and queries on rt/vpr/queries (reliable, keep all: nothing is lost once the
// matcher is matched). Stamps each sample with this process's client id and an increasing sequence
// number, the pair the matcher echoes in its Answer. A writer is created only for the roles the
// inputs have: an extractor of queries never writes enrolments (and needs only the right to query).
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "Descriptor.h"
#include "dds/participant.h"
#include "dds/topics.h"
#include "extractor/expected.h"
#include "extractor/extractor_options.h"
#include "query_answer.h"
#include "request_wire.h"
#include "pipeline/place_encoder.h"

namespace vpr::extractor {

// What the wire needs to know about the frame a descriptor came from.
struct FrameInfo {
  std::string source;
  Role role = Role::kReference;
  int64_t frame = 0;
  int64_t stamp_ns = 0;
  std::string frame_id;  // the camera's header frame_id, the file name (folders), the video file name
  std::string metadata;
};

// The request fields of a frame: source, frame, stamp, frame_id, metadata.
client::ReferenceFields FieldsOf(const FrameInfo& info);

// The wire message of one frame's descriptor and region signature: an ENROL for a reference input, a
// QUERY with `query` for a query input; everything but client_id and sequence_number.
vpr_msgs::msg::Descriptor FrameMessage(const FrameInfo& info, const PlaceEncoding& encoding,
                                       const std::string& vocabulary_id, const client::QueryOptions& query);

// Thread-safe: Publish may be called from every pipeline worker at once.
class DescriptorPublisher {
 public:
  // Creates a writer on the enrolments topic when `enrolments`, on the queries topic when `queries`
  // (of `topics`); throws vpr::Error naming the topic when it cannot.
  DescriptorPublisher(dds::Participant& participant, const dds::TopicNames& topics, std::string client_id,
                      std::string vocabulary_id, client::QueryOptions query, bool enrolments, bool queries);
  ~DescriptorPublisher();  // deletes the writers (and detaches their listeners) first

  // Writes one sample on the topic of the frame's role (sequence numbers are assigned and written in
  // increasing order). Returns the sequence number or why the write failed.
  Expected<uint64_t> Publish(const FrameInfo& info, const PlaceEncoding& encoding);

  // Waits until each writer is matched with at least one reader (a matcher); false on timeout.
  bool WaitForSubscriber(std::chrono::milliseconds timeout);
  // Waits until every matched reader acknowledged every sample written; false on timeout.
  bool WaitForAcknowledgments(std::chrono::milliseconds timeout);
  // The fewest readers any of the writers is matched with (0 without writers).
  int subscribers() const;
  // Whether it has a writer at all (none when every query goes through the client library).
  bool writes() const { return !writers_.empty(); }
  const std::string& client_id() const { return client_id_; }
  uint64_t published() const;
  // "rt/vpr/enrolments and rt/vpr/queries": the topics written, for messages.
  std::string TopicsWritten() const;

 private:
  class Listener;
  struct Writer {
    std::string topic;
    std::unique_ptr<Listener> listener;
    eprosima::fastdds::dds::DataWriter* writer = nullptr;
    int subscribers = 0;  // guarded by match_mutex_
  };
  void OnMatched(Writer& writer, int current_count, int change);

  std::string client_id_;
  std::string vocabulary_id_;
  client::QueryOptions query_;
  std::vector<std::unique_ptr<Writer>> writers_;
  Writer* enrolments_ = nullptr;
  Writer* queries_ = nullptr;
  mutable std::mutex write_mutex_;
  uint64_t next_sequence_ = 1;
  mutable std::mutex match_mutex_;
  std::condition_variable matched_cv_;
};

// "vpr-extractor-<host>-<pid>-<random>": unique per process.
std::string MakeExtractorClientId();

}  // namespace vpr::extractor
