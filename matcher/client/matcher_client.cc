#include "matcher_client.h"

#include <algorithm>

#include "client_id.h"
#include "dds/decode_guard.h"
#include "dds/guid_text.h"
#include "dds/qos.h"
#include "util/check.h"

namespace vpr::client {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

Expectation ExpectationOf(const vpr_msgs::msg::Descriptor& message, uint32_t shards) {
  Expectation e;
  if (message.kind() == vpr_msgs::msg::KIND_QUERY) e.request = Expectation::Request::kQuery;
  if (message.kind() == vpr_msgs::msg::KIND_MAP) e.request = Expectation::Request::kMap;
  if (e.request != Expectation::Request::kEnrolment) e.k = static_cast<int>(message.top_k());
  e.shards = shards;
  return e;
}

RequestTopic TopicOf(const vpr_msgs::msg::Descriptor& message) {
  return message.kind() == vpr_msgs::msg::KIND_QUERY ? RequestTopic::kQueries : RequestTopic::kEnrolments;
}

// Orders statuses for printing: by shard index, then matcher id, then participant.
template <typename Map>
std::vector<HeardMatcher> Sorted(const Map& statuses) {
  std::vector<HeardMatcher> all;
  for (const auto& [participant, s] : statuses) all.push_back({participant, s});
  std::sort(all.begin(), all.end(), [](const HeardMatcher& a, const HeardMatcher& b) {
    if (a.status.shard_index() != b.status.shard_index()) return a.status.shard_index() < b.status.shard_index();
    if (a.status.matcher_id() != b.status.matcher_id()) return a.status.matcher_id() < b.status.matcher_id();
    return a.participant < b.participant;
  });
  return all;
}

std::vector<vpr_msgs::msg::MatcherStatus> StatusesOf(const std::vector<HeardMatcher>& heard) {
  std::vector<vpr_msgs::msg::MatcherStatus> out;
  for (const HeardMatcher& h : heard) out.push_back(h.status);
  return out;
}

}  // namespace

MatcherClient::MatcherClient(ClientOptions options)
    : options_(std::move(options)),
      client_id_(options_.client_id_prefix + MakeClientId()),
      topics_(dds::Topics(options_.dds.topic_namespace)) {
  for (RequestWriter& w : writers_) w.listener = std::make_unique<EndpointListener>(signal_);
  participant_ = std::make_unique<dds::Participant>(options_.dds, options_.name + "/" + client_id_);
  fdds::Topic* status =
      participant_->GetTopic(topics_.matcher_status, dds::ReaderType<vpr_msgs::msg::MatcherStatus>());
  // Readers first, so that answers to the first request have somewhere to go. Every matcher's latest
  // status must fit in the status reader's history (unkeyed topic, StatusReaderQos).
  if (options_.answers) {
    fdds::Topic* answers = participant_->GetTopic(topics_.answers, dds::ReaderType<vpr_msgs::msg::Answer>());
    answer_reader_ =
        participant_->CreateReader(answers, dds::ReliableReaderQos(dds::kAnswerReaderSamples), &answer_listener_);
  }
  status_reader_ =
      participant_->CreateReader(status, dds::StatusReaderQos(dds::kStatusReaderSamples), &status_listener_);
  if (options_.extractor_status) {
    fdds::Topic* extractors =
        participant_->GetTopic(topics_.extractor_status, dds::ReaderType<vpr_msgs::msg::ExtractorStatus>());
    try {
      extractor_status_reader_ =
          participant_->CreateReader(extractors, dds::StatusReaderQos(dds::kStatusReaderSamples), &status_listener_);
    } catch (const Error& e) {
      // A mapper's or localiser's permissions grant matcher_status only (docs/security.md, "Roles").
      if (!participant_->secured()) throw;
      extractor_status_refused_ = e.what();
    }
  }
  receiver_ = std::thread(&MatcherClient::ReceiveLoop, this);
}

MatcherClient::~MatcherClient() {
  stopping_ = true;
  signal_.Notify(true);
  if (receiver_.joinable()) receiver_.join();
  participant_.reset();  // deletes the endpoints while their listeners still exist
}

const std::string& MatcherClient::TopicName(RequestTopic topic) const {
  switch (topic) {
    case RequestTopic::kEnrolments:
      return topics_.enrolments;
    case RequestTopic::kQueries:
      return topics_.queries;
    case RequestTopic::kCommands:
      break;
  }
  return topics_.commands;
}

MatcherClient::RequestWriter& MatcherClient::WriterFor(RequestTopic topic) {
  VPR_CHECK(answer_reader_ != nullptr, "this client reads no answers (ClientOptions::answers is false): it can "
            "only read status, not send requests on '", TopicName(topic), "'");
  std::lock_guard<std::mutex> lock(writers_mutex_);
  RequestWriter& w = writers_[static_cast<int>(topic)];
  if (w.writer != nullptr) return w;
  // This client only writes requests, so their slots are sized by each sample (dds/decode_guard.h).
  fdds::Topic* t = topic == RequestTopic::kCommands
                       ? participant_->GetTopic(TopicName(topic), dds::WriterType<vpr_msgs::msg::Command>())
                       : participant_->GetTopic(TopicName(topic), dds::WriterType<vpr_msgs::msg::Descriptor>());
  w.writer = participant_->CreateWriter(t, dds::ReliableWriterQos(), w.listener.get());
  w.writer_created = true;
  return w;
}

void MatcherClient::ReceiveLoop() {
  vpr_msgs::msg::Answer answer;
  vpr_msgs::msg::MatcherStatus status;
  vpr_msgs::msg::ExtractorStatus extractor;
  fdds::SampleInfo info;
  while (signal_.WaitForData(stopping_)) {
    // Answers to other clients share the topic; only ours are kept.
    while (answer_reader_ && answer_reader_->take_next_sample(&answer, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || answer.client_id() != client_id_) continue;
      NoteAnswerFrom(answer, info.sample_identity.writer_guid().guidPrefix);
      if (answer.sequence_number() != kHandshakeSequenceNumber) mailbox_.Deliver(std::move(answer));
    }
    bool got_status = false;
    while (status_reader_->take_next_sample(&status, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || dds::IsUndecodable(status)) continue;
      std::lock_guard<std::mutex> lock(status_mutex_);
      latest_status_ = status;
      statuses_[dds::GuidPrefixText(info.sample_identity.writer_guid().guidPrefix)] = status;
      got_status = true;
    }
    while (extractor_status_reader_ &&
           extractor_status_reader_->take_next_sample(&extractor, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || dds::IsUndecodable(extractor)) continue;
      std::lock_guard<std::mutex> lock(status_mutex_);
      extractor_statuses_[extractor.client_id()] = {dds::GuidPrefixText(info.sample_identity.writer_guid().guidPrefix),
                                                    extractor};
      got_status = true;
    }
    if (got_status) status_cv_.notify_all();
  }
}

std::string NoMatcherMessage(const dds::DdsOptions& dds, Millis timeout) {
  return detail::Concat("no matcher answered within ", timeout.count(), " ms on domain ", dds.domain,
                        dds.topic_namespace.empty() ? "" : " (namespace '" + dds.topic_namespace + "')",
                        " (is vpr-matcher running with the same --domain and profile? this client uses profile '",
                        dds.profile, "' of ", dds::ProfilesFile(dds), ")");
}

void MatcherClient::FailNoMatcher(Millis timeout) const { throw Error(NoMatcherMessage(options_.dds, timeout)); }

uint64_t MatcherClient::Send(vpr_msgs::msg::Descriptor& message, uint32_t shards, Deadline deadline, Millis timeout) {
  const RequestTopic topic = TopicOf(message);
  EnsureConnected(topic, deadline, timeout);
  const uint64_t sequence_number = next_sequence_++;
  message.client_id(client_id_);
  message.sequence_number(sequence_number);
  mailbox_.Expect(sequence_number, ExpectationOf(message, shards));
  dds::SetLastWriteRefusal("");
  if (!WriterFor(topic).writer->write(&message)) {
    mailbox_.Forget(sequence_number);
    const std::string why = dds::LastWriteRefusal();
    Fail("could not send descriptor ", sequence_number, " on ", TopicName(topic), ": ",
         why.empty() ? "the writer refused it (matcher not keeping up for 10 s?)" : why);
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
  ReferenceFields fields;
  fields.source = source;
  fields.frame = frame;
  fields.stamp_ns = stamp_ns;
  fields.metadata = metadata;
  return Enrol(descriptor, fields, timeout);
}

ReferenceId MatcherClient::Enrol(const VladDescriptor& descriptor, const ReferenceFields& fields, Millis timeout) {
  const Deadline deadline = std::chrono::steady_clock::now() + timeout;
  vpr_msgs::msg::Descriptor message = EnrolmentMessage(descriptor, options_.vocabulary_id, fields);
  const Collected c = Await(Send(message, options_.shards, deadline, timeout), deadline, timeout);
  CheckAnswer(c.answers.front(), vpr_msgs::msg::ANSWER_ENROLLED);
  return c.answers.front().reference_id();
}

QueryAnswer MatcherClient::Query(const VladDescriptor& descriptor, const QueryOptions& options, Millis timeout,
                                 const ReferenceFields& fields) {
  const Deadline deadline = std::chrono::steady_clock::now() + timeout;
  vpr_msgs::msg::Descriptor message = QueryMessage(descriptor, options_.vocabulary_id, options, fields);
  const uint64_t sequence_number =
      Send(message, options.shards > 0 ? options.shards : options_.shards, deadline, timeout);
  return MergeQueryAnswers(Await(sequence_number, deadline, timeout), timeout);
}

QueryAnswer MatcherClient::Map(const VladDescriptor& descriptor, const QueryOptions& options,
                               const ReferenceFields& fields, bool enrol_new_only, Millis timeout) {
  const Deadline deadline = std::chrono::steady_clock::now() + timeout;
  vpr_msgs::msg::Descriptor message = MapMessage(descriptor, options_.vocabulary_id, options, fields, enrol_new_only);
  const uint64_t sequence_number =
      Send(message, options.shards > 0 ? options.shards : options_.shards, deadline, timeout);
  return MergeQueryAnswers(Await(sequence_number, deadline, timeout), timeout);
}

vpr_msgs::msg::Answer MatcherClient::Command(const std::string& command, Millis timeout, const std::string& argument) {
  const Deadline deadline = std::chrono::steady_clock::now() + timeout;
  EnsureConnected(RequestTopic::kCommands, deadline, timeout);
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
  vpr_msgs::msg::Descriptor message = EnrolmentMessage(descriptor, options_.vocabulary_id, fields);
  return Send(message, options_.shards, std::chrono::steady_clock::now() + match_timeout, match_timeout);
}

uint64_t MatcherClient::SendQuery(const VladDescriptor& descriptor, const QueryOptions& options, Millis match_timeout,
                                  const ReferenceFields& fields) {
  vpr_msgs::msg::Descriptor message = QueryMessage(descriptor, options_.vocabulary_id, options, fields);
  return Send(message, options.shards > 0 ? options.shards : options_.shards,
              std::chrono::steady_clock::now() + match_timeout, match_timeout);
}

uint64_t MatcherClient::SendMap(const VladDescriptor& descriptor, const QueryOptions& options,
                                const ReferenceFields& fields, bool enrol_new_only, Millis match_timeout) {
  vpr_msgs::msg::Descriptor message = MapMessage(descriptor, options_.vocabulary_id, options, fields, enrol_new_only);
  return Send(message, options.shards > 0 ? options.shards : options_.shards,
              std::chrono::steady_clock::now() + match_timeout, match_timeout);
}

uint64_t MatcherClient::SendDescriptor(vpr_msgs::msg::Descriptor message, Millis match_timeout) {
  return Send(message, options_.shards, std::chrono::steady_clock::now() + match_timeout, match_timeout);
}

uint64_t MatcherClient::SendCommand(const std::string& command, const std::string& argument, Millis match_timeout) {
  EnsureConnected(RequestTopic::kCommands, std::chrono::steady_clock::now() + match_timeout, match_timeout);
  vpr_msgs::msg::Command message = CommandMessage(command, argument);
  const uint64_t sequence_number = next_sequence_++;
  message.client_id(client_id_);
  message.sequence_number(sequence_number);
  Expectation e;
  e.request = Expectation::Request::kCommand;
  e.shards = options_.shards;
  mailbox_.Expect(sequence_number, e);
  dds::SetLastWriteRefusal("");
  if (!WriterFor(RequestTopic::kCommands).writer->write(&message)) {
    mailbox_.Forget(sequence_number);
    const std::string why = dds::LastWriteRefusal();
    Fail("could not send command '", command, "' on ", topics_.commands, ": ",
         why.empty() ? "the writer refused it" : why);
  }
  return sequence_number;
}

ReferenceId MatcherClient::WaitEnrolled(uint64_t sequence_number, Millis timeout) {
  const vpr_msgs::msg::Answer answer = WaitAnswer(sequence_number, timeout);
  CheckAnswer(answer, vpr_msgs::msg::ANSWER_ENROLLED);
  return answer.reference_id();
}

QueryAnswer MatcherClient::WaitQuery(uint64_t sequence_number, Millis timeout) {
  return MergeQueryAnswers(WaitAnswers(sequence_number, timeout), timeout);
}

vpr_msgs::msg::Answer MatcherClient::WaitAnswer(uint64_t sequence_number, Millis timeout) {
  return CombinedAnswer(WaitAnswers(sequence_number, timeout), timeout);
}

Collected MatcherClient::WaitAnswers(uint64_t sequence_number, Millis timeout) {
  return Await(sequence_number, std::chrono::steady_clock::now() + timeout, timeout);
}

std::optional<vpr_msgs::msg::Answer> MatcherClient::TryTakeAnswer(uint64_t sequence_number) {
  std::optional<Collected> c = mailbox_.TryTake(sequence_number);
  if (!c) return std::nullopt;
  return CombinedAnswer(*c, Millis(0));
}

vpr_msgs::msg::MatcherStatus MatcherClient::LatestStatus(Millis timeout) {
  return WaitForStatus([](const vpr_msgs::msg::MatcherStatus&) { return true; }, timeout);
}

vpr_msgs::msg::MatcherStatus MatcherClient::WaitForStatus(
    const std::function<bool(const vpr_msgs::msg::MatcherStatus&)>& accept, Millis timeout) {
  std::unique_lock<std::mutex> lock(status_mutex_);
  const bool ok = status_cv_.wait_for(lock, timeout, [&] { return latest_status_ && accept(*latest_status_); });
  if (ok) return *latest_status_;
  if (!latest_status_)
    Fail("no matcher status received within ", timeout.count(), " ms on domain ", options_.dds.domain,
         " (is vpr-matcher running with the same --domain and profile?)");
  Fail("the matcher status did not reach the expected state within ", timeout.count(),
       " ms (latest: database_size ", latest_status_->database_size(), ", queries ", latest_status_->queries(),
       ", enrolments ", latest_status_->enrolments(), ", rejected ", latest_status_->rejected(), ", duplicates ",
       latest_status_->duplicates(), ", refused_samples ", latest_status_->refused_samples(), ")");
}

std::vector<HeardMatcher> MatcherClient::MatcherStatuses() const {
  std::lock_guard<std::mutex> lock(status_mutex_);
  return Sorted(statuses_);
}

std::vector<vpr_msgs::msg::MatcherStatus> MatcherClient::Statuses() const { return StatusesOf(MatcherStatuses()); }

std::vector<HeardExtractor> MatcherClient::ExtractorStatuses() const {
  std::lock_guard<std::mutex> lock(status_mutex_);
  std::vector<HeardExtractor> all;
  for (const auto& [client, heard] : extractor_statuses_) all.push_back(heard);
  return all;
}

std::vector<vpr_msgs::msg::MatcherStatus> MatcherClient::WaitForStatuses(
    const std::function<bool(const std::vector<vpr_msgs::msg::MatcherStatus>&)>& accept, Millis timeout) {
  std::vector<vpr_msgs::msg::MatcherStatus> all;
  std::unique_lock<std::mutex> lock(status_mutex_);
  const bool ok = status_cv_.wait_for(lock, timeout, [&] {
    all = StatusesOf(Sorted(statuses_));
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
