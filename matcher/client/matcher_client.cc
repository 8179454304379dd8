#include "matcher_client.h"

#include <algorithm>

#include "AnswerPubSubTypes.h"
#include "CommandPubSubTypes.h"
#include "DescriptorPubSubTypes.h"
#include "MatcherStatusPubSubTypes.h"
#include "client_id.h"
#include "decode_guard.h"
#include "dds/qos.h"
#include "dds/topics.h"
#include "util/check.h"

namespace vpr::client {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

// Every matcher's latest status must fit in the reader's history: with KEEP_LAST 1 (StatusReaderQos)
// the transient-local samples of several shards reaching a late joiner together overwrite each other.
fdds::DataReaderQos StatusesReaderQos() {
  fdds::DataReaderQos q = dds::StatusReaderQos();
  q.history().depth = 256;
  return q;
}

Expectation ExpectationOf(const vpr::msg::Descriptor& message, uint32_t shards) {
  Expectation e;
  if (message.role() == vpr::msg::ROLE_QUERY) {
    e.request = Expectation::Request::kQuery;
    e.k = static_cast<int>(message.top_k());
  }
  e.shards = shards;
  return e;
}

}  // namespace

MatcherClient::MatcherClient(ClientOptions options) : options_(std::move(options)), client_id_(MakeClientId()) {
  participant_ = std::make_unique<dds::Participant>(options_.dds, options_.name + "/" + client_id_);
  fdds::Topic* descriptors =
      participant_->GetTopic(dds::kDescriptorTopic, fdds::TypeSupport(new vpr::msg::DescriptorPubSubType()));
  fdds::Topic* commands =
      participant_->GetTopic(dds::kCommandTopic, fdds::TypeSupport(new vpr::msg::CommandPubSubType()));
  using GuardedAnswer = DecodeGuardedType<vpr::msg::AnswerPubSubType, vpr::msg::Answer>;
  fdds::Topic* answers = participant_->GetTopic(dds::kAnswerTopic, fdds::TypeSupport(new GuardedAnswer()));
  fdds::Topic* status =
      participant_->GetTopic(dds::kStatusTopic, fdds::TypeSupport(new vpr::msg::MatcherStatusPubSubType()));
  // Readers first, so that answers to the first request have somewhere to go.
  answer_reader_ = participant_->CreateReader(answers, dds::ReliableReaderQos(), &answer_listener_);
  status_reader_ = participant_->CreateReader(status, StatusesReaderQos(), &status_listener_);
  descriptor_writer_ = participant_->CreateWriter(descriptors, dds::ReliableWriterQos(), &descriptor_listener_);
  command_writer_ = participant_->CreateWriter(commands, dds::ReliableWriterQos(), &command_listener_);
  receiver_ = std::thread(&MatcherClient::ReceiveLoop, this);
}

MatcherClient::~MatcherClient() {
  stopping_ = true;
  signal_.Notify(true);
  if (receiver_.joinable()) receiver_.join();
  participant_.reset();  // deletes the endpoints while their listeners still exist
}

void MatcherClient::ReceiveLoop() {
  vpr::msg::Answer answer;
  vpr::msg::MatcherStatus status;
  fdds::SampleInfo info;
  while (signal_.WaitForData(stopping_)) {
    // Answers to other clients share the topic; only ours are kept.
    while (answer_reader_->take_next_sample(&answer, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || answer.client_id() != client_id_) continue;
      NoteAnswerFrom(answer, info.sample_identity.writer_guid().guidPrefix);
      if (answer.sequence_number() != kHandshakeSequenceNumber) mailbox_.Deliver(std::move(answer));
    }
    bool got_status = false;
    while (status_reader_->take_next_sample(&status, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      std::lock_guard<std::mutex> lock(status_mutex_);
      latest_status_ = status;
      statuses_[{status.shard_index(), status.matcher_id()}] = status;
      got_status = true;
    }
    if (got_status) status_cv_.notify_all();
  }
}

std::string NoMatcherMessage(const dds::DdsOptions& dds, Millis timeout) {
  return detail::Concat("no matcher answered within ", timeout.count(), " ms on domain ", dds.domain,
                        " (is vpr-matcher running with the same --domain and profile? this client uses profile '",
                        dds.profile, "' of ", dds::ProfilesFile(dds), ")");
}

void MatcherClient::FailNoMatcher(Millis timeout) const { throw Error(NoMatcherMessage(options_.dds, timeout)); }

uint64_t MatcherClient::Send(vpr::msg::Descriptor& message, uint32_t shards, Deadline deadline, Millis timeout) {
  EnsureConnected(deadline, timeout);
  const uint64_t sequence_number = next_sequence_++;
  message.client_id(client_id_);
  message.sequence_number(sequence_number);
  mailbox_.Expect(sequence_number, ExpectationOf(message, shards));
  if (!descriptor_writer_->write(&message)) {
    mailbox_.Forget(sequence_number);
    Fail("could not send descriptor ", sequence_number, " on ", dds::kDescriptorTopic,
         ": the writer refused it (matcher not keeping up for 10 s?)");
  }
  return sequence_number;
}

Collected MatcherClient::Await(uint64_t sequence_number, Deadline deadline, Millis timeout) {
  std::optional<Collected> collected = mailbox_.Wait(sequence_number, deadline);
  if (!collected) FailNoMatcher(timeout);
  return std::move(*collected);
}

ReferenceId MatcherClient::Enrol(const VladDescriptor& descriptor, const std::string& source, int64_t frame,
                                 int64_t stamp_ns, const std::string& metadata, Millis timeout) {
  const Deadline deadline = std::chrono::steady_clock::now() + timeout;
  vpr::msg::Descriptor message =
      EnrolmentMessage(descriptor, options_.vocabulary_id, ReferenceFields{source, frame, stamp_ns, metadata});
  const Collected c = Await(Send(message, options_.shards, deadline, timeout), deadline, timeout);
  CheckAnswer(c.answers.front(), vpr::msg::ANSWER_ENROLLED);
  return c.answers.front().reference_id();
}

QueryAnswer MatcherClient::Query(const VladDescriptor& descriptor, const QueryOptions& options, Millis timeout,
                                 const ReferenceFields& fields) {
  const Deadline deadline = std::chrono::steady_clock::now() + timeout;
  vpr::msg::Descriptor message = QueryMessage(descriptor, options_.vocabulary_id, options, fields);
  const uint64_t sequence_number =
      Send(message, options.shards > 0 ? options.shards : options_.shards, deadline, timeout);
  return MergeQueryAnswers(Await(sequence_number, deadline, timeout), timeout);
}

vpr::msg::Answer MatcherClient::Command(const std::string& command, Millis timeout, const std::string& argument) {
  const Deadline deadline = std::chrono::steady_clock::now() + timeout;
  EnsureConnected(deadline, timeout);
  const uint64_t sequence_number = SendCommand(command, argument, Millis(0));
  return CheckCommandAnswers(Await(sequence_number, deadline, timeout), timeout);
}

bool MatcherClient::Remove(ReferenceId id, Millis timeout) {
  VPR_CHECK(id > 0, "remove: reference ids start at 1, got 0");
  return Command("remove", timeout, std::to_string(id)).removed() > 0;
}

size_t MatcherClient::RemoveSource(const std::string& source, Millis timeout) {
  VPR_CHECK(!source.empty(), "remove: the source name is empty");
  return static_cast<size_t>(Command("remove_source", timeout, source).removed());
}

uint64_t MatcherClient::SendEnrol(const VladDescriptor& descriptor, const ReferenceFields& fields,
                                  Millis match_timeout) {
  vpr::msg::Descriptor message = EnrolmentMessage(descriptor, options_.vocabulary_id, fields);
  return Send(message, options_.shards, std::chrono::steady_clock::now() + match_timeout, match_timeout);
}

uint64_t MatcherClient::SendQuery(const VladDescriptor& descriptor, const QueryOptions& options, Millis match_timeout,
                                  const ReferenceFields& fields) {
  vpr::msg::Descriptor message = QueryMessage(descriptor, options_.vocabulary_id, options, fields);
  return Send(message, options.shards > 0 ? options.shards : options_.shards,
              std::chrono::steady_clock::now() + match_timeout, match_timeout);
}

uint64_t MatcherClient::SendDescriptor(vpr::msg::Descriptor message, Millis match_timeout) {
  return Send(message, options_.shards, std::chrono::steady_clock::now() + match_timeout, match_timeout);
}

uint64_t MatcherClient::SendCommand(const std::string& command, const std::string& argument, Millis match_timeout) {
  EnsureConnected(std::chrono::steady_clock::now() + match_timeout, match_timeout);
  vpr::msg::Command message = CommandMessage(command, argument);
  const uint64_t sequence_number = next_sequence_++;
  message.client_id(client_id_);
  message.sequence_number(sequence_number);
  Expectation e;
  e.request = Expectation::Request::kCommand;
  e.shards = options_.shards;
  mailbox_.Expect(sequence_number, e);
  if (!command_writer_->write(&message)) {
    mailbox_.Forget(sequence_number);
    Fail("could not send command '", command, "' on ", dds::kCommandTopic, ": the writer refused it");
  }
  return sequence_number;
}

ReferenceId MatcherClient::WaitEnrolled(uint64_t sequence_number, Millis timeout) {
  const vpr::msg::Answer answer = WaitAnswer(sequence_number, timeout);
  CheckAnswer(answer, vpr::msg::ANSWER_ENROLLED);
  return answer.reference_id();
}

QueryAnswer MatcherClient::WaitQuery(uint64_t sequence_number, Millis timeout) {
  return MergeQueryAnswers(WaitAnswers(sequence_number, timeout), timeout);
}

vpr::msg::Answer MatcherClient::WaitAnswer(uint64_t sequence_number, Millis timeout) {
  return CombinedAnswer(WaitAnswers(sequence_number, timeout), timeout);
}

Collected MatcherClient::WaitAnswers(uint64_t sequence_number, Millis timeout) {
  return Await(sequence_number, std::chrono::steady_clock::now() + timeout, timeout);
}

std::optional<vpr::msg::Answer> MatcherClient::TryTakeAnswer(uint64_t sequence_number) {
  std::optional<Collected> c = mailbox_.TryTake(sequence_number);
  if (!c) return std::nullopt;
  return CombinedAnswer(*c, Millis(0));
}

vpr::msg::MatcherStatus MatcherClient::LatestStatus(Millis timeout) {
  return WaitForStatus([](const vpr::msg::MatcherStatus&) { return true; }, timeout);
}

vpr::msg::MatcherStatus MatcherClient::WaitForStatus(const std::function<bool(const vpr::msg::MatcherStatus&)>& accept,
                                                     Millis timeout) {
  std::unique_lock<std::mutex> lock(status_mutex_);
  const bool ok = status_cv_.wait_for(lock, timeout, [&] { return latest_status_ && accept(*latest_status_); });
  if (ok) return *latest_status_;
  if (!latest_status_)
    Fail("no matcher status received within ", timeout.count(), " ms on domain ", options_.dds.domain,
         " (is vpr-matcher running with the same --domain and profile?)");
  Fail("the matcher status did not reach the expected state within ", timeout.count(),
       " ms (latest: database_size ", latest_status_->database_size(), ", queries ", latest_status_->queries(),
       ", enrolments ", latest_status_->enrolments(), ", rejected ", latest_status_->rejected(), ")");
}

std::vector<vpr::msg::MatcherStatus> MatcherClient::Statuses() const {
  std::lock_guard<std::mutex> lock(status_mutex_);
  std::vector<vpr::msg::MatcherStatus> all;
  for (const auto& [key, s] : statuses_) all.push_back(s);
  return all;
}

std::vector<vpr::msg::MatcherStatus> MatcherClient::WaitForStatuses(
    const std::function<bool(const std::vector<vpr::msg::MatcherStatus>&)>& accept, Millis timeout) {
  std::vector<vpr::msg::MatcherStatus> all;
  std::unique_lock<std::mutex> lock(status_mutex_);
  const bool ok = status_cv_.wait_for(lock, timeout, [&] {
    all.clear();
    for (const auto& [key, s] : statuses_) all.push_back(s);
    return accept(all);
  });
  if (ok) return all;
  if (all.empty())
    Fail("no matcher status received within ", timeout.count(), " ms on domain ", options_.dds.domain,
         " (is vpr-matcher running with the same --domain and profile?)");
  std::string seen;
  for (const auto& s : all)
    seen += (seen.empty() ? "" : "; ") + s.matcher_id() + " (shard " + std::to_string(s.shard_index()) + " of " +
            std::to_string(s.shard_count()) + ", database_size " + std::to_string(s.database_size()) + ")";
  Fail("the matcher statuses did not reach the expected state within ", timeout.count(), " ms (latest: ", seen, ")");
}

}  // namespace vpr::client
