// Wire adapter for the extractor's output: a frame's VladDescriptor to a vpr::msg::Descriptor on
// rt/vpr/descriptors (reliable, keep all: nothing is lost once the matcher is matched). Stamps each
// sample with this process's client id and an increasing sequence number, the pair the matcher
// echoes in its Answer.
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
#include "extractor/expected.h"
#include "extractor/extractor_options.h"
#include "vlad/vlad_descriptor.h"

namespace vpr::extractor {

// What the wire needs to know about the frame a descriptor came from.
struct FrameInfo {
  std::string source;
  Role role = Role::kReference;
  int64_t frame = 0;
  int64_t stamp_ns = 0;
  std::string metadata;
};

// Query parameters sent with every descriptor of role query.
struct QueryParameters {
  uint32_t top_k = 0;
  std::vector<std::string> include_sources;
  std::vector<std::string> exclude_sources;
  int64_t exclude_recent_frames = 0;  // loop closure (Descriptor.idl)
  int64_t exclude_recent_ns = 0;
};

// Thread-safe: Publish may be called from every pipeline worker at once.
class DescriptorPublisher {
 public:
  // Creates the writer; throws vpr::Error naming the topic when it cannot.
  DescriptorPublisher(dds::Participant& participant, std::string client_id, std::string vocabulary_id,
                      QueryParameters query);
  ~DescriptorPublisher();  // deletes the writer (and detaches its listener) first

  // Writes one sample (sequence numbers are assigned and written in increasing order). Returns the
  // sequence number or why the write failed.
  Expected<uint64_t> Publish(const FrameInfo& info, const VladDescriptor& descriptor);

  // Waits until at least one reader (a matcher) is matched; false on timeout.
  bool WaitForSubscriber(std::chrono::milliseconds timeout);
  // Waits until every matched reader acknowledged every sample written; false on timeout.
  bool WaitForAcknowledgments(std::chrono::milliseconds timeout);
  int subscribers() const;
  const std::string& client_id() const { return client_id_; }
  uint64_t published() const;

 private:
  class Listener;
  void OnMatched(int current_count, int change);

  std::string client_id_;
  std::string vocabulary_id_;
  QueryParameters query_;
  std::unique_ptr<Listener> listener_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
  mutable std::mutex write_mutex_;
  uint64_t next_sequence_ = 1;
  mutable std::mutex match_mutex_;
  std::condition_variable matched_cv_;
  int subscribers_ = 0;
};

// The wire message of one frame's descriptor: everything but client_id and sequence_number. Query
// parameters are set for role query only.
vpr::msg::Descriptor DescriptorMessage(const FrameInfo& info, const VladDescriptor& descriptor,
                                       const std::string& vocabulary_id, const QueryParameters& query);

// "vpr-extractor-<host>-<pid>-<random>": unique per process.
std::string MakeExtractorClientId();

}  // namespace vpr::extractor
