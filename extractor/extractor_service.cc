#include "extractor/extractor_service.h"

#include <cstdio>
#include <thread>

#include "extractor/dds_image_source.h"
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
      vocabulary_(ReadVocabulary(Checked(options_).vocab)),
      spec_(FindModelSpec(options_.model.empty() ? vocabulary_.info().model_id : options_.model)),
      inputs_(InputInfos(options_)),
      stats_(Labels(options_)),
      queue_(static_cast<size_t>(options_.queue)),
      participant_(options_.dds, "vpr-extractor") {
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
  for (const auto& in : options_.inputs) references |= in.role == Role::kReference;
  // Writers only for what the inputs send: with --answers-csv the queries go through the client.
  publisher_ = std::make_unique<DescriptorPublisher>(participant_, dds::Topics(options_.dds.topic_namespace),
                                                     MakeExtractorClientId(), vocabulary_.id(), query_, references,
                                                     options_.HasQueries() && options_.answers_csv.empty());
  if (!options_.answers_csv.empty()) {
    vpr::client::ClientOptions client;
    client.dds = options_.dds;
    client.vocabulary_id = vocabulary_.id();
    client.name = "vpr-extractor-queries";
    client.topics = {vpr::client::RequestTopic::kQueries};
    query_client_ = std::make_unique<vpr::client::MatcherClient>(client);
    LogInfo("queries go out as client ", query_client_->client_id(), " to collect their answers for ",
            options_.answers_csv);
  }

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
        sources_.push_back(std::make_unique<DdsImageSource>(participant_, in.location, s, queue_, stats_));
        break;
    }
  }
  pipeline_ = std::make_unique<ExtractionPipeline>(
      spec_, info.blob, *encoder_, options_.workers, queue_, stats_, SourceIds(options_),
      [this](const Frame& f, const VladDescriptor& d, std::string* error) { return Publish(f, d, error); },
      options_.max_pixels);
  LogInfo("client ", client_id(), ": model ", spec_.name, " blob ", info.blob, ", vocabulary ", vocabulary_.id(),
          " (V=", vocabulary_.V(), " K=", vocabulary_.K(), " N=", info.top_n, " q=", info.step, "), ",
          ToString(options_.vlad.normalization), " normalisation, workers ", pipeline_->workers(), ", queue ",
          options_.queue, ", DDS domain ", options_.dds.domain, " profile ", options_.dds.profile);
}

ExtractorService::~ExtractorService() {
  // Inputs first (no new frames), then the workers (drain), then the DDS writer and readers.
  StopInputs();
  pipeline_.reset();
  sources_.clear();
  query_client_.reset();
  publisher_.reset();
}

bool ExtractorService::Publish(const Frame& frame, const VladDescriptor& descriptor, std::string* error) {
  FrameInfo info = inputs_[frame.source];
  info.frame = frame.frame;
  info.stamp_ns = frame.stamp_ns;
  info.frame_id = frame.frame_id;
  info.metadata = frame.metadata;
  if (query_client_ && info.role == Role::kQuery) {
    // The client keeps the answer in its mailbox until Finish() takes it; the matcher was matched
    // before any input started, so no wait here (a matcher that left makes this throw: counted).
    const uint64_t seq = query_client_->SendDescriptor(
        FrameMessage(info, descriptor, vocabulary_.id(), query_), std::chrono::milliseconds(0));
    answers_.Record(seq, info);
    return true;
  }
  const Expected<uint64_t> sent = publisher_->Publish(info, descriptor);
  if (!sent) *error = sent.error();
  return sent.ok();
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
  started_ = last_stats_ = Clock::now();
  last_snapshot_.assign(stats_.size(), CountersSnapshot{});
  auto stopping = [&] { return stop_ || (interrupted && *interrupted); };
  pipeline_->Start();
  StartInputs(/*live=*/true);
  // Ready before waiting for a matcher: systemd would otherwise fail the start of a robot whose
  // matcher is not up yet.
  notifier_.Ready();

  bool has_finite = false;
  for (const auto& in : options_.inputs) has_finite |= !in.live();
  if (has_finite) {
    // Folder and video frames are never dropped, so they wait for someone to receive them.
    LogInfo("waiting up to ", options_.wait_matcher_ms, " ms for a matcher",
            publisher_->writes() ? " on " + publisher_->TopicsWritten() : std::string());
    const auto deadline = Clock::now() + std::chrono::milliseconds(options_.wait_matcher_ms);
    auto matched = [&] {
      return (!publisher_->writes() || publisher_->subscribers() > 0) &&
             (!query_client_ || query_client_->WaitForMatcher(Millis(0)));
    };
    // In slices, so that SIGINT is not ignored while waiting.
    while (!matched() && !stopping() && Clock::now() < deadline) {
      notifier_.WatchdogTick();
      if (publisher_->writes() && publisher_->subscribers() == 0) {
        publisher_->WaitForSubscriber(Millis(100));
      } else {
        query_client_->WaitForMatcher(Millis(100));
      }
    }
    if (stopping()) return Finish();
    if (!matched()) {
      Fail("no matcher ", query_client_ ? "(descriptor subscriber and answer publisher) " : "",
           "was discovered within ", options_.wait_matcher_ms, " ms on DDS domain ", options_.dds.domain,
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
    if (options_.stats_interval_ms > 0 &&
        Clock::now() - last_stats_ >= std::chrono::milliseconds(options_.stats_interval_ms))
      LogStats();
  }
  return Finish();
}

int ExtractorService::Finish() {
  notifier_.Stopping();
  StopInputs();
  queue_.Close();
  pipeline_->Join();  // what was queued is still encoded and published
  if (publisher_->published() > 0 || answers_.size() > 0)
    LogInfo("every frame encoded after ", Seconds(Clock::now() - started_), " s; waiting for acknowledgements",
            query_client_ ? " and answers" : "");
  int code = 0;
  const auto timeout = std::chrono::milliseconds(options_.finish_timeout_ms);
  if (publisher_->published() > 0 && !publisher_->WaitForAcknowledgments(timeout)) {
    LogWarn("not every descriptor was acknowledged within ", options_.finish_timeout_ms, " ms (",
            publisher_->subscribers(), " subscribers matched)");
    code = 1;
  }
  if (query_client_) {
    const size_t missing = answers_.Collect(*query_client_, Clock::now() + timeout);
    if (missing > 0) {
      LogWarn(missing, " of ", answers_.size(), " queries got no answer within ", options_.finish_timeout_ms, " ms");
      code = 1;
    }
    answers_.WriteCsv(options_.answers_csv, SourceIds(options_));
    LogInfo("wrote ", answers_.size(), " query answers to ", options_.answers_csv);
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
    text += "  " + stats_.Line(s) + "\n";
  }
  char rate[64];
  std::snprintf(rate, sizeof rate, " (%.2f encoded/s)\n", elapsed > 0 ? total.encoded / elapsed : 0.0);
  text += "  total: " + SourceStats::Format(total) + rate;
  return text;
}

}  // namespace vpr::extractor
