#include "matcher_service.h"

#include <cstdio>
#include <filesystem>

#include "answer_wire.h"
#include "db/database_file.h"
#include "db/durable_database.h"
#include "decision_flags.h"
#include "dds/decode_guard.h"
#include "dds/guid_text.h"
#include "dds/middleware_log.h"
#include "dds/qos.h"
#include "dds/topics.h"
#include "io/input_file.h"
#include "io/vocabulary_file.h"
#include "shard_record.h"
#include "status_wire.h"
#include "util/check.h"
#include "util/service_notify.h"

namespace vpr::matcher {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

// Queries waiting for a worker; beyond this the dispatcher stops taking samples (see util/bounded_queue.h).
// With the query reader's own kQueryReaderSamples this bounds the queries held (docs/dds.md "Bounds").
constexpr size_t kQueryQueueCapacity = 64;
// Most enrolments applied together (about 40 KB each at V=128, K=384, 22 words).
constexpr size_t kMaxEnrolmentBatch = 128;

// Without --database: an in-memory database. With it: snapshot FILE + journal FILE.journal, locked
// (FILE.lock) and opened (snapshot loaded, journal replayed, a torn tail cut and logged) by
// DurableDatabase, which refuses (naming both ids) files of another vocabulary, and any damage it
// cannot prove harmless unless --salvage.
// `on_checkpoint`: every checkpoint's report (the metrics), or empty.
std::unique_ptr<ReferenceStore> OpenDatabase(const MatcherOptions& o, const VocabularyIdentity& v,
                                             std::function<void(const CheckpointReport&)> on_checkpoint,
                                             std::string* origin) {
  DatabaseOptions d;
  d.vocabulary_id = v.id;
  d.V = v.V;
  d.K = v.K;
  d.threads = o.search_threads;
  d.half_precision = o.half_precision;
  if (o.database_path.empty()) {
    *origin = "new in-memory database (no --database: nothing is saved)";
    return std::make_unique<MemoryStore>(CreateDatabase(d));
  }
  // A FIFO or device would block or never end when read: refused before anything is opened.
  CheckRegularFileOrAbsent(o.database_path, "--database");
  CheckRegularFileOrAbsent(JournalPathOf(o.database_path), "--database's journal");
  // Fail now rather than at the first enrolment.
  const std::filesystem::path parent = std::filesystem::absolute(o.database_path).parent_path();
  VPR_CHECK(std::filesystem::is_directory(parent), "--database '", o.database_path, "': folder '", parent.string(),
            "' does not exist");
  DurableDatabaseOptions options;
  options.snapshot_file = o.database_path;
  options.journal_file = JournalPathOf(o.database_path);
  options.lock_file = LockPathOf(o.database_path);
  options.salvage = o.salvage;
  options.database = d;
  options.on_checkpoint = std::move(on_checkpoint);
  auto durable = std::make_unique<DurableDatabase>(options);
  const RecoveryReport& r = durable->recovery();
  // A shard's snapshot holds only its references: refuse one saved by another shard (shard_record.h).
  if (r.snapshot_loaded) CheckSnapshotShard(o.database_path, o.shard, durable->database());
  *origin = std::to_string(durable->database().size()) + " references loaded from " + o.database_path + " (" +
            (r.snapshot_loaded ? std::to_string(r.snapshot_references) + " in the snapshot" : "no snapshot yet") +
            ", " + std::to_string(r.replay.records) + " records replayed from journal " + options.journal_file +
            (r.previous_journal_found ? " and " + std::to_string(r.previous.records) + " from " +
                                            options.journal_file + ".prev"
                                      : "") +
            "; locked " + options.lock_file + ")";
  return durable;
}

}  // namespace

MatcherService::MatcherService(const MatcherOptions& options)
    : options_(options), started_(Clock::now()), latency_(static_cast<size_t>(options.latency_window)),
      queries_(kQueryQueueCapacity) {
  options_.Check();
  {
    const Vocabulary vocabulary = ReadVocabulary(options_.vocabulary_path);
    vocabulary_ = {vocabulary.id(), vocabulary.V(), vocabulary.K()};
  }
  // Listening before the database loads: a port in use fails the start at once.
  if (options_.metrics.enabled()) metrics_ = std::make_unique<MatcherMetrics>(options_.metrics, options_.matcher_id);
  std::function<void(const CheckpointReport&)> on_checkpoint;
  if (metrics_) on_checkpoint = [metrics = metrics_.get()](const CheckpointReport& r) { metrics->ObserveCheckpoint(r); };
  std::string origin;
  store_ = OpenDatabase(options_, vocabulary_, std::move(on_checkpoint), &origin);
  // Recorded before any snapshot of this shard is written, so every one of them has its record.
  if (options_.shard.sharded() && !options_.database_path.empty()) WriteShardRecord(options_.database_path, options_.shard);
  writer_ = std::make_unique<DatabaseWriter>(*store_);
  HandlerOptions h;
  h.matcher_id = options_.matcher_id;
  h.default_top_k = options_.top_k;
  h.decision = options_.decision;
  h.shard = options_.shard;
  if (metrics_) h.on_rejected = [metrics = metrics_.get()](const std::string& kind) { metrics->CountRejection(kind); };
  handler_ = std::make_unique<RequestHandler>(vocabulary_, writer_->database(), *writer_, h);

  dds::RouteMiddlewareLog();  // counts the samples Fast DDS drops for exceeding their type's maximum
  participant_ = std::make_unique<dds::Participant>(options_.dds, "vpr-matcher/" + options_.matcher_id);
  participant_guid_ = dds::GuidPrefixText(participant_->get()->guid().guidPrefix);
  const dds::TopicNames topics = dds::Topics(options_.dds.topic_namespace);
  // What the matcher reads is bounded and checked before it is decoded (dds/decode_guard.h); what it
  // writes takes the memory of each sample only.
  fdds::Topic* enrolments =
      participant_->GetTopic(topics.enrolments, dds::ReaderType<vpr_msgs::msg::Descriptor>());
  fdds::Topic* queries = participant_->GetTopic(topics.queries, dds::ReaderType<vpr_msgs::msg::Descriptor>());
  fdds::Topic* commands = participant_->GetTopic(topics.commands, dds::ReaderType<vpr_msgs::msg::Command>());
  fdds::Topic* answers = participant_->GetTopic(topics.answers, dds::WriterType<vpr_msgs::msg::Answer>());
  fdds::Topic* status =
      participant_->GetTopic(topics.matcher_status, dds::WriterType<vpr_msgs::msg::MatcherStatus>());
  // Writers first: a client that matches the readers can be answered at once.
  answer_writer_ = participant_->CreateWriter(answers, dds::ReliableWriterQos());
  status_writer_ = participant_->CreateWriter(status, dds::StatusWriterQos());
  enrolment_reader_ =
      participant_->CreateReader(enrolments, dds::ReliableReaderQos(dds::kEnrolmentReaderSamples), &signal_);
  query_reader_ = participant_->CreateReader(queries, dds::ReliableReaderQos(dds::kQueryReaderSamples), &signal_);
  command_reader_ =
      participant_->CreateReader(commands, dds::ReliableReaderQos(dds::kCommandReaderSamples), &signal_);
  if (metrics_) ServeMetrics();

  LogInfo("serving vocabulary " + vocabulary_.id + " (V=" + std::to_string(vocabulary_.V) +
          ", K=" + std::to_string(vocabulary_.K) + "), " + origin + ", DDS domain " +
          std::to_string(options_.dds.domain) + " profile '" + options_.dds.profile + "'" +
          (options_.dds.topic_namespace.empty() ? "" : ", namespace '" + options_.dds.topic_namespace + "'") +
          ", participant " + participant_guid_ + (options_.shard.sharded() ? ", " + options_.shard.Describe() : "") +
          (options_.half_precision ? ", values stored in half precision" : "") + "; decisions: " +
          DescribeDecisions(options_.decision));
  if (metrics_) LogInfo("metrics on http://" + metrics_->address() + "/metrics");
}

MatcherService::~MatcherService() {
  if (metrics_) metrics_->Close();  // no scrape reads the handler or participant being destroyed
  // run() normally joined them; a service destroyed without run() returning still stops cleanly.
  {
    std::lock_guard<std::mutex> lock(run_mutex_);
    stopping_ = true;
  }
  signal_.Wake();
  queries_.Close();
  run_cv_.notify_all();
  for (std::thread& t : threads_)
    if (t.joinable()) t.join();
}

void MatcherService::stop() {
  {
    std::lock_guard<std::mutex> lock(run_mutex_);
    stop_requested_ = true;
  }
  run_cv_.notify_all();
}

void MatcherService::run(const std::atomic<bool>* interrupted) {
  // Logged first: whoever sees this matcher's status or answers finds the line already written.
  LogInfo("ready");
  threads_.emplace_back(&MatcherService::DispatchLoop, this);
  for (int i = 0; i < options_.threads; ++i) threads_.emplace_back(&MatcherService::QueryLoop, this);
  threads_.emplace_back(&MatcherService::StatusLoop, this);
  // systemd (Type=notify): ready once the threads serve; the watchdog is fed from this loop.
  ServiceNotifier notifier;
  notifier.Ready();
  {
    std::unique_lock<std::mutex> lock(run_mutex_);
    while (!stop_requested_ && !(interrupted && interrupted->load())) {
      run_cv_.wait_for(lock, std::chrono::milliseconds(50));
      notifier.WatchdogTick();
    }
  }
  notifier.Stopping();
  LogInfo("stopping");
  // Dispatcher first (no new work), then the workers finish what is queued, then the status.
  {
    std::lock_guard<std::mutex> lock(run_mutex_);  // so the status thread cannot miss the wake-up
    stopping_ = true;
  }
  signal_.Wake();
  threads_.front().join();
  queries_.Close();
  run_cv_.notify_all();
  for (size_t i = 1; i < threads_.size(); ++i) threads_[i].join();
  threads_.clear();
  if (!options_.database_path.empty()) {
    writer_->Save();
    LogInfo("saved " + std::to_string(writer_->database().size()) + " references to " + options_.database_path);
  }
}

void MatcherService::DispatchLoop() {
  try {
    while (!stopping_) {
      signal_.Wait();
      // Rounds until nothing is waiting (a signal raised meanwhile only makes the next Wait return).
      while (!stopping_) {
        bool took = DrainCommands();
        took |= DrainEnrolments();
        std::vector<ReceivedDescriptor> queries = TakeQueries();
        if (!queries.empty()) {
          took = true;
          // The enrolments that arrived while the queries were taken: a query sees every enrolment
          // that reached this matcher before it did (each topic keeps its own order; this fixes the
          // order between the two).
          DrainEnrolments();
          // Tickets in arrival order, taken here on the one dispatcher thread: each source's sequence
          // sees its queries in that order although workers decide them concurrently.
          for (ReceivedDescriptor& q : queries) {
            q.ticket = handler_->Admit(q.request);
            if (!queries_.Push(std::move(q))) return;  // closed: stopping
          }
        }
        if (!took) break;
      }
    }
  } catch (const std::exception& e) {
    LogError("dispatcher failed, stopping: ", e.what());
    stop();
  }
}

bool MatcherService::DrainCommands() {
  vpr_msgs::msg::Command command;
  fdds::SampleInfo info;
  bool took = false;
  while (!stopping_ && command_reader_->take_next_sample(&command, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    took = true;
    const Clock::time_point received = Clock::now();
    vpr_msgs::msg::Answer answer = handler_->HandleCommand(command, received);
    WriteAnswer(answer, received, false);
  }
  return took;
}

bool MatcherService::DrainEnrolments() {
  // Enrolments and maps (and malformed samples, which the handler refuses) in arrival order; the ones
  // taken one after the other are applied together.
  std::vector<ReceivedDescriptor> enrolments;
  auto apply = [&] {
    if (enrolments.empty()) return;
    std::vector<vpr_msgs::msg::Answer> answers = handler_->HandleEnrolments(enrolments);
    for (size_t i = 0; i < answers.size(); ++i) WriteAnswer(answers[i], enrolments[i].received, true);
    enrolments.clear();
  };
  fdds::SampleInfo info;
  bool took = false;
  while (!stopping_) {
    ReceivedDescriptor e;
    if (enrolment_reader_->take_next_sample(&e.request, &info) != ReturnCode_t::RETCODE_OK) break;
    if (!info.valid_data) continue;
    took = true;
    e.received = Clock::now();
    if (!dds::IsUndecodable(e.request) && e.request.kind() == vpr_msgs::msg::KIND_PING) {
      vpr_msgs::msg::Answer answer = handler_->HandlePing(e.request);
      WriteAnswer(answer, e.received, false);
      continue;
    }
    // Every shard reads every enrolment; only its owner answers it (the rule in shard_identity.h).
    if (!handler_->IsMine(e.request)) continue;
    enrolments.push_back(std::move(e));
    if (enrolments.size() >= kMaxEnrolmentBatch) apply();
  }
  apply();
  return took;
}

std::vector<ReceivedDescriptor> MatcherService::TakeQueries() {
  std::vector<ReceivedDescriptor> queries;
  fdds::SampleInfo info;
  while (!stopping_ && queries.size() < kQueryQueueCapacity) {
    ReceivedDescriptor q;
    if (query_reader_->take_next_sample(&q.request, &info) != ReturnCode_t::RETCODE_OK) break;
    if (!info.valid_data) continue;
    q.received = Clock::now();
    if (!dds::IsUndecodable(q.request) && q.request.kind() == vpr_msgs::msg::KIND_PING) {
      vpr_msgs::msg::Answer answer = handler_->HandlePing(q.request);
      WriteAnswer(answer, q.received, false);
      continue;
    }
    if (!handler_->IsMine(q.request)) continue;  // a malformed sample another shard owns
    queries.push_back(std::move(q));
  }
  return queries;
}

void MatcherService::QueryLoop() {
  try {
    while (std::optional<ReceivedDescriptor> q = queries_.Pop()) {
      vpr_msgs::msg::Answer answer = handler_->HandleQuery(q->request, q->received, std::move(q->ticket));
      WriteAnswer(answer, q->received, true);
    }
  } catch (const std::exception& e) {
    LogError("query worker failed, stopping: ", e.what());
    stop();
  }
}

void MatcherService::WriteAnswer(vpr_msgs::msg::Answer& answer, Clock::time_point received, bool record_latency) {
  dds::SetLastWriteRefusal("");
  if (!answer_writer_->write(&answer)) {
    const std::string why = dds::LastWriteRefusal();
    ProcessLog().WriteRepeated(
        LogLevel::kWarn, "answer not written|" + answer.client_id(),
        "could not write the answer to client '" + answer.client_id() + "' (sequence " +
            std::to_string(answer.sequence_number()) + "): " +
            (why.empty() ? "the answer writer refused it (no client acknowledging for 10 s?)" : why));
    if (why.empty()) return;
    // An answer over a wire bound (a reference enrolled before the bounds, with metadata longer
    // than 64 KiB, or 1000 matches of large metadata): the client still gets one, saying so.
    SetError(answer, "the answer could not be sent: " + why);
    if (!answer_writer_->write(&answer)) return;
  }
  const float ms = MillisecondsSince(received);
  if (record_latency) latency_.Record(ms);
  if (metrics_) metrics_->ObserveAnswer(answer.kind(), ms / 1000.0);
}

void MatcherService::StatusLoop() {
  try {
    std::unique_lock<std::mutex> lock(run_mutex_);
    while (!stopping_) {
      lock.unlock();
      PublishStatus();
      ProcessLog().FlushRepeats();  // counts of repeated log lines whose window has passed
      lock.lock();
      run_cv_.wait_for(lock, std::chrono::milliseconds(options_.status_period_ms), [&] { return stopping_.load(); });
    }
  } catch (const std::exception& e) {
    LogError("status publisher failed: ", e.what());
  }
}

void MatcherService::ServeMetrics() {
  MatcherScrapeSources s;
  s.vocabulary = vocabulary_;
  s.shard = options_.shard;
  const DatabaseWriter* writer = writer_.get();
  const RequestHandler* handler = handler_.get();
  const dds::Participant* participant = participant_.get();
  s.database = [writer]() -> const ReferenceDatabase& { return writer->database(); };
  s.counters = [handler] { return handler->counters(); };
  // As the status counts them (status_wire.h): the handler's refusals and Fast DDS's drops.
  s.refused_samples = [handler] { return handler->counters().refused_samples + dds::OversizedSamplesDropped(); };
  s.refused_participants = [participant] { return participant->refused_participants(); };
  if (!options_.database_path.empty()) {
    s.journal_bytes = [writer] { return writer->journal_bytes(); };
    s.journal_records = [writer] { return writer->journal_records(); };
  }
  metrics_->Serve(std::move(s));
}

void MatcherService::PublishStatus() {
  StatusSnapshot s;
  s.matcher_id = options_.matcher_id;
  s.participant = participant_guid_;
  s.uptime_ms = static_cast<uint64_t>(
      std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - started_).count());
  s.vocabulary = vocabulary_;
  s.database_size = writer_->database().size();
  s.counters = handler_->counters();
  s.oversized_samples = dds::OversizedSamplesDropped();
  s.refused_participants = participant_->refused_participants();
  s.journal_bytes = writer_->journal_bytes();
  s.latency = latency_.Percentiles();
  s.shard = options_.shard;
  vpr_msgs::msg::MatcherStatus message = ToWire(s);
  if (!status_writer_->write(&message))
    ProcessLog().WriteRepeated(LogLevel::kWarn, "status not written", "could not write the status sample");
}

}  // namespace vpr::matcher
