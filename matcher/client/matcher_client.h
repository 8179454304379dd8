// The client side of vpr-matcher: enrol references, query places, run commands, read the status,
// over DDS (docs/dds.md, "Wire protocol"). Used by the `vpr enrol|query|status|save` commands and
// by the extractor.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "MatcherStatus.h"
#include "answer_mailbox.h"
#include "dds/participant.h"
#include "endpoint_listener.h"
#include "query_answer.h"
#include "request_wire.h"
#include "vlad/vlad_descriptor.h"

namespace vpr::client {

using Millis = std::chrono::milliseconds;

// "no matcher answered within N ms on domain D (is vpr-matcher running with the same --domain and
// profile? ...)": the error every request that timed out throws.
std::string NoMatcherMessage(const dds::DdsOptions& dds, Millis timeout);

struct ClientOptions {
  dds::DdsOptions dds;          // domain and profile: the matcher's own
  std::string vocabulary_id;    // Vocabulary::id() of the descriptors sent (needed by Enrol and Query only)
  std::string name = "vpr-client";  // participant name (the client id is appended)
};

// Its own participant, a writer of Descriptors and of Commands, a reader of Answers that keeps only
// those carrying its client_id, and a reader of MatcherStatus. Every request gets the next sequence
// number; the matcher echoes (client_id, sequence_number) in its Answer.
// Thread-safety: every method may be called from any number of threads at once.
class MatcherClient {
 public:
  // Throws vpr::Error naming the DDS entity that could not be created.
  explicit MatcherClient(ClientOptions options);
  ~MatcherClient();
  MatcherClient(const MatcherClient&) = delete;
  MatcherClient& operator=(const MatcherClient&) = delete;

  const std::string& client_id() const { return client_id_; }
  const ClientOptions& options() const { return options_; }
  bool UsesProfileTransportsOnly() const { return participant_->UsesProfileTransportsOnly(); }

  // True once a matcher's descriptor reader and answer writer are matched with this client.
  bool WaitForMatcher(Millis timeout);

  // Synchronous requests: throw vpr::Error with the matcher's reason on ANSWER_ERROR, or "no matcher
  // answered within N ms on domain D ..." when nothing came back within `timeout`.
  ReferenceId Enrol(const VladDescriptor& descriptor, const std::string& source, int64_t frame, int64_t stamp_ns,
                    const std::string& metadata, Millis timeout);
  QueryAnswer Query(const VladDescriptor& descriptor, const QueryOptions& options, Millis timeout);
  // "save" (the matcher writes its database file) or "ping"; returns once the matcher has done it.
  void Command(const std::string& command, Millis timeout, const std::string& argument = "");

  // Asynchronous requests: send now (waiting up to `match_timeout` for a matcher to be matched),
  // return the sequence number; collect the answer later with the Wait* calls below. Many may be in
  // flight at once.
  uint64_t SendEnrol(const VladDescriptor& descriptor, const ReferenceFields& fields, Millis match_timeout);
  uint64_t SendQuery(const VladDescriptor& descriptor, const QueryOptions& options, Millis match_timeout,
                     const ReferenceFields& fields = {});
  // Sends a message built by the caller as it is (client_id and sequence_number are overwritten);
  // for tools and tests that need a descriptor the library would not build.
  uint64_t SendDescriptor(vpr::msg::Descriptor message, Millis match_timeout);
  uint64_t SendCommand(const std::string& command, const std::string& argument, Millis match_timeout);

  // The answer to request `sequence_number`; throws as the synchronous calls do. After a timeout the
  // request is abandoned (a late answer is dropped).
  ReferenceId WaitEnrolled(uint64_t sequence_number, Millis timeout);
  QueryAnswer WaitQuery(uint64_t sequence_number, Millis timeout);
  // Any kind, ANSWER_ERROR included (not thrown); throws only on timeout.
  vpr::msg::Answer WaitAnswer(uint64_t sequence_number, Millis timeout);
  // Non-blocking: the answer if it has arrived.
  std::optional<vpr::msg::Answer> TryTakeAnswer(uint64_t sequence_number) { return mailbox_.TryTake(sequence_number); }
  size_t outstanding() const { return mailbox_.outstanding(); }

  // The newest MatcherStatus (a late joiner gets the last one published at once: transient local).
  vpr::msg::MatcherStatus LatestStatus(Millis timeout);
  // The first status, newest first, for which `accept` is true (e.g. counts reached); throws on timeout.
  vpr::msg::MatcherStatus WaitForStatus(const std::function<bool(const vpr::msg::MatcherStatus&)>& accept,
                                        Millis timeout);

 private:
  using Deadline = std::chrono::steady_clock::time_point;
  void ReceiveLoop();
  void WaitMatched(const EndpointListener& writer_side, Deadline deadline, Millis timeout);
  uint64_t Send(vpr::msg::Descriptor& message, Deadline deadline, Millis timeout);
  vpr::msg::Answer Await(uint64_t sequence_number, Deadline deadline, Millis timeout);
  [[noreturn]] void FailNoMatcher(Millis timeout) const;

  const ClientOptions options_;
  const std::string client_id_;
  std::atomic<uint64_t> next_sequence_{1};
  AnswerMailbox mailbox_;

  std::mutex status_mutex_;
  std::condition_variable status_cv_;
  std::optional<vpr::msg::MatcherStatus> latest_status_;

  // Declared before the participant so they outlive the endpoints they listen to.
  EventSignal signal_;
  EndpointListener descriptor_listener_{signal_};
  EndpointListener command_listener_{signal_};
  EndpointListener answer_listener_{signal_};
  EndpointListener status_listener_{signal_};
  std::unique_ptr<dds::Participant> participant_;
  eprosima::fastdds::dds::DataWriter* descriptor_writer_ = nullptr;
  eprosima::fastdds::dds::DataWriter* command_writer_ = nullptr;
  eprosima::fastdds::dds::DataReader* answer_reader_ = nullptr;
  eprosima::fastdds::dds::DataReader* status_reader_ = nullptr;

  std::atomic<bool> stopping_{false};
  std::thread receiver_;
};

}  // namespace vpr::client
