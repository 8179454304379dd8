// vpr-extractor: camera images, video or image folders in, Region-VLAD descriptors out on
// rt/vpr/enrolments and rt/vpr/queries (docs/dds.md, "Extractor"). Inputs feed one bounded queue; a
// pool of workers (each with its own network) encodes; every descriptor goes to the matcher through
// one MatcherClient and is held in the delivery window until the matcher's own answer resolves it.
#pragma once

#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "cnn/model_spec.h"
#include "delivery_report.h"
#include "delivery_window.h"
#include "extractor/answer_table.h"
#include "extractor/extraction_pipeline.h"
#include "extractor/extractor_metrics.h"
#include "extractor/extractor_options.h"
#include "extractor/frame_message.h"
#include "extractor/frame_source.h"
#include "extractor/status_publisher.h"
#include "matcher_client.h"
#include "pipeline/place_encoder.h"
#include "util/service_notify.h"
#include "vlad/vocabulary.h"

namespace vpr::extractor {

// Confirmed delivery, shared with `vpr enrol` (matcher/client/delivery_window.h).
using client::DeliveryOptions;
using client::DeliveryReport;
using client::DeliveryWindow;
using client::FrameOutcome;
using client::Outcome;

// One instance per process. run() on one thread; stop() from any thread or a signal handler.
class ExtractorService {
 public:
  // Loads the vocabulary and model, creates the DDS entities and the workers' networks, opens the
  // inputs. Throws vpr::Error naming the file, flag or DDS entity that failed.
  explicit ExtractorService(ExtractorOptions options);
  ~ExtractorService();

  // Runs until stop() or `*interrupted` (checked every 100 ms), or, with exit_when_done, until every
  // folder/video frame is encoded and handed to the delivery window. Then stops the inputs, drains
  // the queue, waits for the matcher's answers (finish_timeout_ms), writes answers_csv and
  // not_stored_file and prints the summary on stdout. Returns the exit code: 0 when every frame was
  // stored (or, a query, answered), else 1. Throws vpr::Error when no matcher appears within
  // wait_matcher_ms for folder/video input.
  int run(const std::atomic<bool>* interrupted = nullptr);
  // Async-signal-safe: only sets a flag.
  void stop() { stop_ = true; }

  const SourceStats& stats() const { return stats_; }
  const std::string& client_id() const { return client_->client_id(); }
  std::string Summary() const;

 private:
  void StartInputs(bool live);
  void StopInputs();
  bool FiniteInputsDone() const;
  bool Publish(const Frame& frame, const PlaceEncoding& encoding, std::string* error);
  FrameInfo InfoOf(const Frame& frame) const;
  void OnResolved(const FrameOutcome& outcome, const vpr_msgs::msg::Answer* answer);
  // `gave_up`: the matcher answered nothing for finish_timeout_ms during the run; no more waiting.
  int Finish(bool gave_up = false);
  void LogStats();
  void PublishStatus();
  void NoteError(int source, const std::string& error);

  ExtractorOptions options_;
  // With --metrics-port: made first (a port in use fails the start at once) and destroyed last (the
  // workers and the window report to it); its endpoint is closed first thing in the destructor.
  std::unique_ptr<ExtractorMetrics> metrics_;
  Vocabulary vocabulary_;
  ModelSpec spec_;
  std::unique_ptr<PlaceEncoder> encoder_;
  std::vector<FrameInfo> inputs_;  // per input: source id and role (frame fields unused)
  SourceStats stats_;
  FrameQueue queue_;
  client::QueryOptions query_;
  EnrolmentKeys keys_;
  // Enrolments and queries go out through one client (one participant, one client id, answers
  // collected for both); camera inputs read on its participant too.
  std::unique_ptr<vpr::client::MatcherClient> client_;
  DeliveryReport report_;
  AnswerTable answers_;
  std::unique_ptr<DeliveryWindow> window_;
  std::vector<std::unique_ptr<FrameSource>> sources_;
  std::unique_ptr<ExtractionPipeline> pipeline_;
  std::atomic<bool> stop_{false};
  std::chrono::steady_clock::time_point started_;
  std::chrono::steady_clock::time_point last_stats_;
  std::vector<CountersSnapshot> last_snapshot_;
  std::unique_ptr<StatusPublisher> status_;  // null with --status-period-ms 0
  std::chrono::steady_clock::time_point last_status_;
  std::vector<uint64_t> encoded_at_last_status_;
  std::mutex errors_mutex_;
  std::vector<std::string> last_errors_;  // per input, for the status
  ServiceNotifier notifier_;  // systemd Type=notify: READY, WATCHDOG from run()'s loops, STOPPING
};

}  // namespace vpr::extractor
