// The client side of vpr-matcher: enrol references, query places, run commands, read the status,
// over DDS (docs/dds.md, "Wire protocol"). Used by the `vpr enrol|query|status|save` commands and
// by the extractor.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "MatcherStatus.h"
#include "answer_mailbox.h"
#include "dds/participant.h"
#include "endpoint_listener.h"
#include "query_answer.h"
#include "request_wire.h"
#include "shard_merge.h"
#include "vlad/vlad_descriptor.h"

namespace vpr::client {

using Millis = std::chrono::milliseconds;

// The handshake's pings carry this sequence number; requests are numbered from 1.
constexpr uint64_t kHandshakeSequenceNumber = 0;

// "no matcher answered within N ms on domain D (is vpr-matcher running with the same --domain and
// profile? ...)": the error every request that timed out throws.
std::string NoMatcherMessage(const dds::DdsOptions& dds, Millis timeout);

struct ClientOptions {
  dds::DdsOptions dds;          // domain and profile: the matcher's own
  std::string vocabulary_id;    // Vocabulary::id() of the descriptors sent (needed by Enrol and Query only)
  std::string name = "vpr-client";  // participant name (the client id is appended)
  // Shards the matcher is split into (docs/dds.md, "Sharding"): queries, commands and the handshake
  // wait for this many; 0 = learn it from the answers (each carries its shard_count).
  uint32_t shards = 0;
};

// Which shards have completed the handshake with a client (WaitForMatcher).
struct ShardsReady {
  uint32_t shard_count = 0;     // ClientOptions::shards, else what the answers said; 0 = none answered yet
  std::vector<uint32_t> ready;  // ascending
  bool complete() const { return shard_count > 0 && ready.size() == shard_count; }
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

  // The handshake: pings (a "ping" Command with sequence number 0, which no request uses) every
  // 100 ms until every expected shard (ClientOptions::shards, else the shard_count of the answers)
  // has answered one and its descriptor reader is matched with this client's writer. An answer
  // proves that the matcher's answer writer has matched this client's reader; before that, answers
  // (volatile) could be lost. True when complete within `timeout`; remembered, so later calls return
  // at once (0 only pings when due: for polling).
  bool WaitForMatcher(Millis timeout);
  // The same, returning how far it got: some shards may be ready while others never answer.
  ShardsReady Handshake(Millis timeout);
  ShardsReady shards_ready() const;

  // Synchronous requests: throw vpr::Error with the matcher's reason on ANSWER_ERROR, or "no matcher
  // answered within N ms on domain D ..." when nothing came back within `timeout`. Every request
  // first makes sure at least one shard completed the handshake (within its timeout).
  // Enrol waits for the one answer of the shard that owns the reference; Query for the answers of
  // every shard, merged (MergeQueryAnswers), partial when some shard missed the deadline or refused;
  // Command for every shard's completion.
  ReferenceId Enrol(const VladDescriptor& descriptor, const std::string& source, int64_t frame, int64_t stamp_ns,
                    const std::string& metadata, Millis timeout);
  // `fields` name the query's own source, frame and stamp (needed by the recent-frame exclusions).
  QueryAnswer Query(const VladDescriptor& descriptor, const QueryOptions& options, Millis timeout,
                    const ReferenceFields& fields = {});
  // "save" (the matcher writes its database file) or "ping"; returns once every shard has done it.
  // Returns the merged ANSWER_DONE (CheckCommandAnswers).
  vpr::msg::Answer Command(const std::string& command, Millis timeout, const std::string& argument = "");
  // Removes one reference by the id its enrolment returned (false: no such reference), or every
  // reference of `source` (the number removed, over all shards). Durable on return, like Enrol.
  // Throws when some shard refused or did not answer (the removal may then be incomplete: repeat it).
  bool Remove(ReferenceId id, Millis timeout);
  size_t RemoveSource(const std::string& source, Millis timeout);

  // Asynchronous requests: send now (waiting up to `match_timeout` for a first shard's handshake
  // when none has completed it), return the sequence number; collect the answer later with the Wait* calls below. Many may be in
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
  // Any kind, ANSWER_ERROR included (not thrown): the one answer, or the shards' answers combined
  // (CombinedAnswer); throws only when nothing came back within the timeout.
  vpr::msg::Answer WaitAnswer(uint64_t sequence_number, Millis timeout);
  // Every shard's answer as it came (complete, or what arrived by the timeout); throws when none came.
  Collected WaitAnswers(uint64_t sequence_number, Millis timeout);
  // Non-blocking: the (combined) answer once every expected answer has arrived.
  std::optional<vpr::msg::Answer> TryTakeAnswer(uint64_t sequence_number);
  size_t outstanding() const { return mailbox_.outstanding(); }

  // The newest MatcherStatus of any matcher (a late joiner gets the last one each published at once:
  // transient local).
  vpr::msg::MatcherStatus LatestStatus(Millis timeout);
  // The first status, newest first, for which `accept` is true (e.g. counts reached); throws on timeout.
  vpr::msg::MatcherStatus WaitForStatus(const std::function<bool(const vpr::msg::MatcherStatus&)>& accept,
                                        Millis timeout);
  // The latest status of every matcher heard from (by shard index, then matcher id).
  std::vector<vpr::msg::MatcherStatus> Statuses() const;
  // Waits until `accept` holds for Statuses(); returns them. Throws on timeout, naming what it has.
  std::vector<vpr::msg::MatcherStatus> WaitForStatuses(
      const std::function<bool(const std::vector<vpr::msg::MatcherStatus>&)>& accept, Millis timeout);

 private:
  using Deadline = std::chrono::steady_clock::time_point;
  using GuidPrefix = EndpointListener::GuidPrefix;
  void ReceiveLoop();
  void NoteAnswerFrom(const vpr::msg::Answer& answer, const GuidPrefix& participant);
  ShardsReady HandshakeUntil(Deadline deadline);
  void PingIfDue();
  // Before a request: at least one shard has completed the handshake (trying until `deadline`).
  void EnsureConnected(Deadline deadline, Millis timeout);
  // Sends a descriptor expecting its answers from `shards` shards (0 = learn it).
  uint64_t Send(vpr::msg::Descriptor& message, uint32_t shards, Deadline deadline, Millis timeout);
  Collected Await(uint64_t sequence_number, Deadline deadline, Millis timeout);
  [[noreturn]] void FailNoMatcher(Millis timeout) const;

  const ClientOptions options_;
  const std::string client_id_;
  std::atomic<uint64_t> next_sequence_{1};
  AnswerMailbox mailbox_;

  // Handshake state: the participant each shard answered from (the latest), the shard count learned.
  mutable std::mutex ready_mutex_;
  std::map<uint32_t, GuidPrefix> answered_;
  uint32_t learned_shard_count_ = 0;
  Deadline next_ping_{};  // no ping before this (the retry period)

  mutable std::mutex status_mutex_;
  std::condition_variable status_cv_;
  std::optional<vpr::msg::MatcherStatus> latest_status_;
  std::map<std::pair<uint32_t, std::string>, vpr::msg::MatcherStatus> statuses_;  // (shard, matcher id)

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
