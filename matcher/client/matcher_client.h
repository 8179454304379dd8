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

#include "ExtractorStatus.h"
#include "MatcherStatus.h"
#include "answer_mailbox.h"
#include "dds/participant.h"
#include "dds/topics.h"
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

// The topics a client writes requests on, each a right of its own (docs/dds.md, "Topics").
enum class RequestTopic { kEnrolments, kQueries, kCommands };

struct ClientOptions {
  dds::DdsOptions dds;          // domain, profile and topic namespace: the matcher's own
  std::string vocabulary_id;    // Vocabulary::id() of the descriptors sent (needed by Enrol and Query only)
  std::string name = "vpr-client";  // participant name (the client id is appended)
  std::string client_id_prefix;     // put before the generated client id (e.g. "vpr-extractor-")
  // Shards the matcher is split into (docs/dds.md, "Sharding"): queries, commands and the handshake
  // wait for this many; 0 = learn it from the answers (each carries its shard_count).
  uint32_t shards = 0;
  // The topics the handshake (WaitForMatcher, Handshake) readies, pinging on each: those this client
  // will write. A writer is created only when first needed (the handshake, or the first request on its
  // topic), so a client that only queries never creates an enrolment writer and needs only the
  // right to query.
  std::vector<RequestTopic> topics = {RequestTopic::kQueries};
  // Read answers (false: a status-only client such as `vpr status`, which then needs only status
  // rights, docs/security.md; every request throws).
  bool answers = true;
  // Also read every extractor's status (ExtractorStatuses). A secured participant whose permissions do
  // not grant extractor_status goes on without it (extractor_status_refused() says why).
  bool extractor_status = false;
};

// A status as heard: the DDS participant that wrote it (its GUID prefix as DDS reports the writer,
// dds/guid_text.h; not what the status says of itself) and the sample.
template <typename Status>
struct Heard {
  std::string participant;
  Status status;
};
using HeardMatcher = Heard<vpr_msgs::msg::MatcherStatus>;
using HeardExtractor = Heard<vpr_msgs::msg::ExtractorStatus>;

// Which shards have completed the handshake with a client (WaitForMatcher).
struct ShardsReady {
  uint32_t shard_count = 0;     // ClientOptions::shards, else what the answers said; 0 = none answered yet
  std::vector<uint32_t> ready;  // ascending
  bool complete() const { return shard_count > 0 && ready.size() == shard_count; }
};

// Its own participant, writers of the request topics it uses (created on first use), a reader of
// Answers that keeps only those carrying its client_id, and a reader of MatcherStatus. Every request
// gets the next sequence number; the matcher echoes (client_id, sequence_number) in its Answer.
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
  // The client's participant, for a program's other endpoints on the same participant (the
  // extractor's camera readers); create them before the first request (creation is not thread-safe).
  dds::Participant& participant() { return *participant_; }

  // The handshake: pings on each of ClientOptions::topics (a Descriptor of kind PING on enrolments
  // or queries, a "ping" Command on commands; sequence number 0, which no request uses) every 100 ms
  // until every expected shard (ClientOptions::shards, else the shard_count of the answers) has
  // answered one and its reader of each of those topics is matched with this client's writer. An
  // answer proves that the matcher's answer writer has matched this client's reader; before that,
  // answers (volatile) could be lost. True when complete within `timeout`; remembered, so later calls
  // return at once (0 only pings when due: for polling).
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
  // An enrolment repeating an idempotency key already stored returns that reference's id (the
  // answer's duplicate flag says so: WaitAnswer).
  ReferenceId Enrol(const VladDescriptor& descriptor, const std::string& source, int64_t frame, int64_t stamp_ns,
                    const std::string& metadata, Millis timeout);
  ReferenceId Enrol(const VladDescriptor& descriptor, const ReferenceFields& fields, Millis timeout);
  // `fields` name the query's own source, frame and stamp (needed by the recent-frame exclusions).
  QueryAnswer Query(const VladDescriptor& descriptor, const QueryOptions& options, Millis timeout,
                    const ReferenceFields& fields = {});
  // Query, then enrol, in one request (map while localising): the answer's matches are the query's
  // (seeing every enrolment before it), `enrolled` / `reference_id` / `duplicate` say what became of
  // the enrolment (not enrolled when `enrol_new_only` and the place is known). Sent on enrolments.
  QueryAnswer Map(const VladDescriptor& descriptor, const QueryOptions& options, const ReferenceFields& fields,
                  bool enrol_new_only, Millis timeout);
  // "save" (the matcher writes its database file) or "ping"; returns once every shard has done it.
  // Returns the merged ANSWER_DONE (CheckCommandAnswers).
  vpr_msgs::msg::Answer Command(const std::string& command, Millis timeout, const std::string& argument = "");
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
  uint64_t SendMap(const VladDescriptor& descriptor, const QueryOptions& options, const ReferenceFields& fields,
                   bool enrol_new_only, Millis match_timeout);
  // Sends a message built by the caller as it is (client_id and sequence_number are overwritten), on
  // the topic its kind goes to (QUERY: queries, else enrolments); for tools and tests that need a
  // descriptor the library would not build.
  uint64_t SendDescriptor(vpr_msgs::msg::Descriptor message, Millis match_timeout);
  uint64_t SendCommand(const std::string& command, const std::string& argument, Millis match_timeout);

  // The answer to request `sequence_number`; throws as the synchronous calls do. After a timeout the
  // request is abandoned (a late answer is dropped).
  ReferenceId WaitEnrolled(uint64_t sequence_number, Millis timeout);
  QueryAnswer WaitQuery(uint64_t sequence_number, Millis timeout);  // a query's or a map's
  // Any kind, ANSWER_ERROR included (not thrown): the one answer, or the shards' answers combined
  // (CombinedAnswer); throws only when nothing came back within the timeout.
  vpr_msgs::msg::Answer WaitAnswer(uint64_t sequence_number, Millis timeout);
  // Every shard's answer as it came (complete, or what arrived by the timeout); throws when none came.
  Collected WaitAnswers(uint64_t sequence_number, Millis timeout);
  // Non-blocking: the (combined) answer once every expected answer has arrived.
  std::optional<vpr_msgs::msg::Answer> TryTakeAnswer(uint64_t sequence_number);
  size_t outstanding() const { return mailbox_.outstanding(); }

  // The newest MatcherStatus of any matcher (a late joiner gets the last one each published at once:
  // transient local).
  vpr_msgs::msg::MatcherStatus LatestStatus(Millis timeout);
  // The first status, newest first, for which `accept` is true (e.g. counts reached); throws on timeout.
  vpr_msgs::msg::MatcherStatus WaitForStatus(const std::function<bool(const vpr_msgs::msg::MatcherStatus&)>& accept,
                                        Millis timeout);
  // The latest status of every matcher participant heard from (by shard index, then matcher id, then
  // participant): two matchers answering as one shard show as two entries.
  std::vector<vpr_msgs::msg::MatcherStatus> Statuses() const;
  std::vector<HeardMatcher> MatcherStatuses() const;
  // The latest status of every extractor heard from (ClientOptions::extractor_status), by client id.
  std::vector<HeardExtractor> ExtractorStatuses() const;
  // Why extractor statuses are not read although asked for (the reader refused by this participant's
  // DDS-Security permissions); empty when they are read or were not asked for.
  const std::string& extractor_status_refused() const { return extractor_status_refused_; }
  // Waits until `accept` holds for Statuses(); returns them. Throws on timeout, naming what it has.
  std::vector<vpr_msgs::msg::MatcherStatus> WaitForStatuses(
      const std::function<bool(const std::vector<vpr_msgs::msg::MatcherStatus>&)>& accept, Millis timeout);

 private:
  using Deadline = std::chrono::steady_clock::time_point;
  using GuidPrefix = EndpointListener::GuidPrefix;
  // One request topic's writer, created on first use; its listener exists from the start, so that
  // the handshake can read it without the lock that writer creation holds (Fast DDS may call the
  // listener from inside create_datawriter).
  struct RequestWriter {
    std::unique_ptr<EndpointListener> listener;
    eprosima::fastdds::dds::DataWriter* writer = nullptr;  // guarded by writers_mutex_
    std::atomic<bool> writer_created{false};
  };
  void ReceiveLoop();
  void NoteAnswerFrom(const vpr_msgs::msg::Answer& answer, const GuidPrefix& participant);
  RequestWriter& WriterFor(RequestTopic topic);
  const std::string& TopicName(RequestTopic topic) const;
  ShardsReady ReadyOn(const std::vector<RequestTopic>& topics) const;
  ShardsReady HandshakeUntil(Deadline deadline, const std::vector<RequestTopic>& topics);
  void PingIfDue(const std::vector<RequestTopic>& topics);
  // Before a request on `topic`: at least one shard has completed the handshake on it (trying until
  // `deadline`).
  void EnsureConnected(RequestTopic topic, Deadline deadline, Millis timeout);
  // Sends a descriptor (on the topic of its kind) expecting its answers from `shards` shards (0 = learn it).
  uint64_t Send(vpr_msgs::msg::Descriptor& message, uint32_t shards, Deadline deadline, Millis timeout);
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
  std::optional<vpr_msgs::msg::MatcherStatus> latest_status_;
  std::map<std::string, vpr_msgs::msg::MatcherStatus> statuses_;           // by writer participant
  std::map<std::string, HeardExtractor> extractor_statuses_;               // by client id

  // Declared before the participant so they outlive the endpoints they listen to.
  EventSignal signal_;
  EndpointListener answer_listener_{signal_};
  EndpointListener status_listener_{signal_};
  const dds::TopicNames topics_;
  std::unique_ptr<dds::Participant> participant_;
  mutable std::mutex writers_mutex_;  // creating writers (the participant's creation calls are not thread-safe)
  RequestWriter writers_[3];          // by RequestTopic
  eprosima::fastdds::dds::DataReader* answer_reader_ = nullptr;
  eprosima::fastdds::dds::DataReader* status_reader_ = nullptr;
  eprosima::fastdds::dds::DataReader* extractor_status_reader_ = nullptr;
  std::string extractor_status_refused_;

  std::atomic<bool> stopping_{false};
  std::thread receiver_;
};

}  // namespace vpr::client
