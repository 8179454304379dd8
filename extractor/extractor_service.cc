#include "extractor/extractor_service.h"

#include <cstdio>
#include <thread>

#include "extractor/dds_image_source.h"
#include "extractor/extractor_status_wire.h"
#include "extractor/frame_message.h"
#include "extractor/image_folder_source.h"
#include "extractor/video_source.h"
#include "io/vocabulary_file.h"
#include "util/log.h"

namespace vpr::extractor {

namespace {

using Clock = std::chrono::steady_clock;
using Millis = std::chrono::milliseconds;

std::vector<FrameInfo> InputInfos(const ExtractorOptions& o) {
  std::vector<FrameInfo> out;
  for (const auto& in : o.inputs) {
    FrameInfo f;
    f.source = in.SourceId();
    f.role = in.role;
    out.push_back(f);
  }
  return out;
}

std::vector<std::string> Labels(const ExtractorOptions& o) {
  std::vector<std::string> out;
  for (const auto& in : o.inputs) out.push_back(in.Label());
  return out;
}

std::vector<std::string> SourceIds(const ExtractorOptions& o) {
  std::vector<std::string> out;
  for (const auto& in : o.inputs) out.push_back(in.SourceId());
  return out;
}

// Checks the options first, so that a bad flag is reported before anything is loaded.
const ExtractorOptions& Checked(const ExtractorOptions& o) {
  o.Check();
  return o;
}

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

}  // namespace

ExtractorService::ExtractorService(ExtractorOptions options)
    : options_(std::move(options)),
      metrics_(Checked(options_).metrics.enabled() ? std::make_unique<ExtractorMetrics>(options_.metrics, InputInfos(options_))
                                                   : nullptr),
      vocabulary_(ReadVocabulary(options_.vocab)),
      spec_(FindModelSpec(options_.model.empty() ? vocabulary_.info().model_id : options_.model)),
      inputs_(InputInfos(options_)),
      stats_(Labels(options_)),
      queue_(static_cast<size_t>(options_.queue)),
      report_(SourceIds(options_)),
      last_errors_(options_.inputs.size()) {
  const VocabularyInfo& info = vocabulary_.info();
  VPR_CHECK(spec_.name == info.model_id, "vocabulary ", vocabulary_.id(), " (", options_.vocab,
            ") was learned for model '", info.model_id, "' but --model gives '", spec_.name, "'");
  encoder_ = std::make_unique<PlaceEncoder>(vocabulary_, RegionOptions{info.top_n, info.step}, options_.vlad);

  query_.k = options_.top_k;
  query_.include_sources = options_.include_sources;
  query_.exclude_sources = options_.exclude_sources;
  query_.exclude_recent_frames = options_.exclude_recent_frames;
  query_.exclude_recent_ns = static_cast<int64_t>(options_.exclude_recent_seconds * 1e9);
  bool references = false;
  // Map requests go on the enrolments topic (they enrol), and are probed like enrolments.
  for (const auto& in : options_.inputs) references |= in.role == Role::kReference || in.role == Role::kMap;

  // Only the topics the inputs send on: an extractor of queries needs only the right to query.
  vpr::client::ClientOptions client;
  client.dds = options_.dds;
  client.vocabulary_id = vocabulary_.id();
  client.name = "vpr-extractor";
  client.client_id_prefix = kExtractorClientIdPrefix;
  client.topics.clear();
  if (references) client.topics.push_back(vpr::client::RequestTopic::kEnrolments);
  if (options_.HasQueries()) client.topics.push_back(vpr::client::RequestTopic::kQueries);
  client_ = std::make_unique<vpr::client::MatcherClient>(client);
  // A run-unique key prefix stores again what an earlier run stored, yet keeps this run's re-sends
  // idempotent (allow_duplicate on the wire would store every re-send).
  if (options_.allow_duplicates) keys_.run_prefix = client_->client_id();

  DeliveryOptions delivery;
  delivery.max_in_flight = options_.max_in_flight;
  delivery.resend_after_ms = options_.resend_after_ms;
  delivery.probe_on_enrolments = references;
  window_ = std::make_unique<DeliveryWindow>(
      *client_, delivery, [this](const FrameOutcome& o, const vpr_msgs::msg::Answer* a) { OnResolved(o, a); });

  // On the client's participant, before any request (entity creation is not thread-safe).
  if (options_.status_period_ms > 0)
    status_ = std::make_unique<StatusPublisher>(client_->participant(), options_.dds.topic_namespace);
  for (size_t i = 0; i < options_.inputs.size(); ++i) {
    const InputOptions& in = options_.inputs[i];
    const int s = static_cast<int>(i);
    switch (in.kind) {
      case InputKind::kImageFolder:
        sources_.push_back(std::make_unique<ImageFolderSource>(in.location, s, queue_, stats_));
        break;
      case InputKind::kVideoFile:
      case InputKind::kCameraDevice:
        sources_.push_back(std::make_unique<VideoSource>(in.location, in.kind == InputKind::kCameraDevice, s,
                                                         queue_, stats_));
        break;
      case InputKind::kDdsCamera:
      case InputKind::kDdsTopic:
        sources_.push_back(std::make_unique<DdsImageSource>(client_->participant(), in, s, queue_, stats_));
        break;
    }
  }
  pipeline_ = std::make_unique<ExtractionPipeline>(
      spec_, info.blob, *encoder_, options_.workers, queue_, stats_, SourceIds(options_),
      [this](const Frame& f, const PlaceEncoding& e, std::string* error) { return Publish(f, e, error); },
      [this](const Frame& f, const std::string& reason) {
        NoteError(f.source, reason);
        // A folder's or video's frame is owed to the matcher; a live camera's malformed sample is
        // counted (like a dropped one) but does not fail the run.
        FrameOutcome o;
        o.frame = InfoOf(f);
        o.outcome = Outcome::kFailed;
        o.reason = reason;
        if (metrics_) metrics_->CountOutcome(o);
        if (options_.inputs[f.source].live()) return;
        report_.Add(o);
      },
      static_cast<uint64_t>(options_.max_pixels));
  if (metrics_) {
    pipeline_->OnEncoded([m = metrics_.get()](const Frame& f, double seconds) { m->ObserveEncoded(f.source, seconds); });
    metrics_->Serve(stats_, *window_, options_.max_in_flight, queue_);
  }
  LogInfo("client ", client_id(), ": model ", spec_.name, " blob ", info.blob, ", vocabulary ", vocabulary_.id(), " (V=",
      vocabulary_.V(), " K=", vocabulary_.K(), " N=", info.top_n, " q=", info.step, "), ",
      ToString(options_.vlad.normalization), " normalisation, workers ", pipeline_->workers(), ", queue ",
      options_.queue, ", in flight at most ", options_.max_in_flight, ", DDS domain ", options_.dds.domain,
      " profile ", options_.dds.profile);
  if (metrics_) LogInfo("metrics on http://", metrics_->address(), "/metrics");
}

ExtractorService::~ExtractorService() {
  if (metrics_) metrics_->Close();  // no scrape reads the parts destroyed below
  // Inputs first (no new frames), then the workers (drain), then the window and the client.
  StopInputs();
  if (window_) window_->FinishBy(Clock::now());  // workers waiting for room give up
  pipeline_.reset();
  sources_.clear();
  window_.reset();
  client_.reset();
}

FrameInfo ExtractorService::InfoOf(const Frame& frame) const {
  FrameInfo info = inputs_[frame.source];
  info.frame = frame.frame;
  info.stamp_ns = frame.stamp_ns;
  info.frame_id = frame.frame_id;
  info.metadata = frame.metadata;
  return info;
}

bool ExtractorService::Publish(const Frame& frame, const PlaceEncoding& encoding, std::string* error) {
  const FrameInfo info = InfoOf(frame);
  return window_->Submit(info, FrameMessage(info, encoding, vocabulary_.id(), query_, keys_, options_.enrol_new_only),
                         error);
}

void ExtractorService::OnResolved(const FrameOutcome& outcome, const vpr_msgs::msg::Answer* answer) {
  if (metrics_) metrics_->CountOutcome(outcome);
  if (!client::Delivered(outcome.outcome)) {
    for (size_t i = 0; i < inputs_.size(); ++i)
      if (inputs_[i].source == outcome.frame.source) NoteError(static_cast<int>(i), outcome.reason);
  }
  report_.Add(outcome);
  if (outcome.frame.role == Role::kQuery || outcome.frame.role == Role::kMap)
    answers_.Add(answer ? ToAnswerRecord(outcome.frame, *answer) : UnansweredRecord(outcome.frame, outcome.reason));
  if (outcome.outcome == Outcome::kRejected)
    LogWarn("source ", outcome.frame.source, " frame ", outcome.frame.frame, ": rejected by the matcher: ", outcome.reason);
}

void ExtractorService::StartInputs(bool live) {
  for (size_t i = 0; i < sources_.size(); ++i)
    if (options_.inputs[i].live() == live) sources_[i]->Start();
}

void ExtractorService::StopInputs() {
  for (auto& s : sources_) s->Stop();
}

bool ExtractorService::FiniteInputsDone() const {
  for (size_t i = 0; i < sources_.size(); ++i)
    if (!options_.inputs[i].live() && !sources_[i]->done()) return false;
  return true;
}

int ExtractorService::run(const std::atomic<bool>* interrupted) {
  started_ = last_stats_ = last_status_ = Clock::now();
  last_snapshot_.assign(stats_.size(), CountersSnapshot{});
  encoded_at_last_status_.assign(stats_.size(), 0);
  PublishStatus();
  auto stopping = [&] { return stop_ || (interrupted && *interrupted); };
  pipeline_->Start();
  // The handshake starts now for every input (it creates the request writers, so a matcher discovers
  // them): a live frame that finds no matcher yet waits in the delivery window, bounded.
  client_->WaitForMatcher(Millis(0));
  StartInputs(/*live=*/true);
  // Ready before waiting for a matcher: systemd would otherwise fail the start of a robot whose
  // matcher is not up yet.
  notifier_.Ready();

  bool has_finite = false;
  for (const auto& in : options_.inputs) has_finite |= !in.live();
  if (has_finite) {
    // Folder and video frames are never dropped, so they wait for a matcher to answer the handshake.
    LogInfo("waiting up to ", options_.wait_matcher_ms, " ms for a matcher");
    const auto deadline = Clock::now() + std::chrono::milliseconds(options_.wait_matcher_ms);
    // In slices, so that SIGINT is not ignored while waiting.
    bool matched = false;
    while (!(matched = client_->WaitForMatcher(Millis(0))) && !stopping() && Clock::now() < deadline) {
      notifier_.WatchdogTick();
      client_->WaitForMatcher(Millis(100));
    }
    if (stopping()) return Finish();
    if (!matched) {
      Fail("no matcher answered within ", options_.wait_matcher_ms, " ms on DDS domain ", options_.dds.domain,
           " with profile '", options_.dds.profile,
           "': start vpr-matcher with the same --domain and profile, or raise --wait-matcher-ms");
    }
    LogInfo("matcher found after ", static_cast<int>(Seconds(Clock::now() - started_) * 1000), " ms; starting input");
    StartInputs(/*live=*/false);
  }

  bool announced_done = false;
  while (!stopping()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));  // polling a flag a signal handler sets
    ProcessLog().FlushRepeats();  // counts of repeated log lines whose window has passed
    notifier_.WatchdogTick();
    if (has_finite && !options_.HasLiveInputs() && FiniteInputsDone()) {
      if (options_.exit_when_done) break;
      if (!announced_done) LogInfo("all folder/video input delivered; running until SIGINT (see --exit-when-done)");
      announced_done = true;
    }
    // Folder/video input whose matcher went silent: waited for within --finish-timeout-ms, then the
    // run ends (a live input keeps running: its frames wait in the window or are dropped, counted).
    if (!options_.HasLiveInputs() && window_->Stalled() >= std::chrono::milliseconds(options_.finish_timeout_ms)) {
      LogError("the matcher answered none of ", window_->in_flight(), " requests for ", options_.finish_timeout_ms,
          " ms (--finish-timeout-ms): giving up; the frames not stored are listed below");
      return Finish(/*gave_up=*/true);
    }
    if (options_.stats_interval_ms > 0 &&
        Clock::now() - last_stats_ >= std::chrono::milliseconds(options_.stats_interval_ms))
      LogStats();
    if (status_ && Clock::now() - last_status_ >= std::chrono::milliseconds(options_.status_period_ms))
      PublishStatus();
  }
  return Finish();
}

int ExtractorService::Finish(bool gave_up) {
  notifier_.Stopping();
  // First the deadline: workers waiting for room in the window give up at it, so that the inputs
  // they hold up can stop.
  window_->FinishBy(Clock::now() + std::chrono::milliseconds(gave_up ? 0 : options_.finish_timeout_ms));
  // Having given up, every remaining folder/video frame still goes through (each fails at once as
  // not sent), so that the not-stored list names all of them.
  while (gave_up && !FiniteInputsDone()) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  StopInputs();
  queue_.Close();
  pipeline_->Join();  // what was queued is still encoded and handed to the window
  if (window_->in_flight() > 0)
    LogInfo("every frame encoded after ", Seconds(Clock::now() - started_), " s; waiting up to ",
        options_.finish_timeout_ms, " ms for the matcher's answers to ", window_->in_flight(), " requests");
  const size_t unconfirmed = window_->Drain();
  PublishStatus();  // the final counts, for whoever listens while the process exits
  if (unconfirmed > 0)
    LogWarn(unconfirmed, " requests got no answer from the matcher within ", options_.finish_timeout_ms,
        " ms");
  int code = report_.AllDelivered() ? 0 : 1;
  try {
    if (!options_.answers_csv.empty()) {
      answers_.WriteCsv(options_.answers_csv, SourceIds(options_));
      LogInfo("wrote ", answers_.size(), " query answers to ", options_.answers_csv);
    }
    if (!options_.not_stored_file.empty()) report_.WriteNotDelivered(options_.not_stored_file);
  } catch (const Error& e) {
    LogError(e.what());
    code = 1;
  }
  const std::string summary = Summary();
  std::fwrite(summary.data(), 1, summary.size(), stdout);
  std::fflush(stdout);
  return code;
}

void ExtractorService::LogStats() {
  const double dt = Seconds(Clock::now() - last_stats_);
  last_stats_ = Clock::now();
  for (int s = 0; s < stats_.size(); ++s) {
    const CountersSnapshot now = stats_.Snapshot(s);
    const CountersSnapshot& before = last_snapshot_[s];
    if (now.received == before.received && now.failed == before.failed && now.lost == before.lost) continue;
    char rate[64];
    std::snprintf(rate, sizeof rate, " (%.1f encoded/s, %llu dropped in the last %.1f s)",
                  (now.encoded - before.encoded) / dt, static_cast<unsigned long long>(now.dropped - before.dropped),
                  dt);
    LogInfo(stats_.Line(s), rate);
    last_snapshot_[s] = now;
  }
}

void ExtractorService::NoteError(int source, const std::string& error) {
  std::lock_guard<std::mutex> lock(errors_mutex_);
  last_errors_.at(static_cast<size_t>(source)) = error;
}

void ExtractorService::PublishStatus() {
  if (!status_) return;
  const auto now = Clock::now();
  const double dt = Seconds(now - last_status_);
  last_status_ = now;
  std::vector<float> rates(inputs_.size());
  std::vector<uint64_t> confirmed(inputs_.size()), rejected(inputs_.size());
  for (size_t i = 0; i < inputs_.size(); ++i) {
    const uint64_t encoded = stats_.Snapshot(static_cast<int>(i)).encoded;
    rates[i] = dt > 0 ? static_cast<float>((encoded - encoded_at_last_status_[i]) / dt) : 0.f;
    encoded_at_last_status_[i] = encoded;
    const std::string& s = inputs_[i].source;
    confirmed[i] = report_.Count(s, Outcome::kStored) + report_.Count(s, Outcome::kDuplicate) +
                   report_.Count(s, Outcome::kAnswered);
    rejected[i] = report_.Count(s, Outcome::kRejected);
  }
  std::vector<std::string> errors;
  {
    std::lock_guard<std::mutex> lock(errors_mutex_);
    errors = last_errors_;
  }
  const auto uptime = std::chrono::duration_cast<Millis>(now - started_).count();
  status_->Publish(ExtractorStatusMessage(client_id(), static_cast<uint64_t>(uptime), inputs_, stats_, rates, errors,
                                          confirmed, rejected));
}

std::string ExtractorService::Summary() const {
  const double elapsed = Seconds(Clock::now() - started_);
  CountersSnapshot total;
  std::string text = detail::Concat("vpr-extractor summary (client ", client_id(), ", ", elapsed, " s):\n");
  for (int s = 0; s < stats_.size(); ++s) {
    const CountersSnapshot c = stats_.Snapshot(s);
    total.received += c.received;
    total.encoded += c.encoded;
    total.published += c.published;
    total.dropped += c.dropped;
    total.lost += c.lost;
    total.failed += c.failed;
    total.skipped += c.skipped;
    text += "  " + stats_.Line(s) + "\n";
  }
  char rate[64];
  std::snprintf(rate, sizeof rate, " (%.2f encoded/s)\n", elapsed > 0 ? total.encoded / elapsed : 0.0);
  text += "  total: " + SourceStats::Format(total) + rate;
  text += detail::Concat("  requests sent ", window_->sent(), " (re-sent ", window_->resent(), ")\n");
  text += report_.Summary(options_.not_stored_file);
  return text;
}

}  // namespace vpr::extractor
