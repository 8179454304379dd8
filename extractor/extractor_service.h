// vpr-extractor: camera images, video or image folders in, Region-VLAD descriptors out on
// rt/vpr/descriptors (docs/dds.md, "Extractor"). Inputs feed one bounded queue; a pool of workers
// (each with its own network) encodes; the descriptor publisher writes each result as it is done.
#pragma once

#include <atomic>
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "cnn/model_spec.h"
#include "dds/participant.h"
#include "extractor/answer_table.h"
#include "extractor/descriptor_publisher.h"
#include "extractor/extraction_pipeline.h"
#include "extractor/extractor_options.h"
#include "extractor/frame_source.h"
#include "pipeline/place_encoder.h"
#include "util/service_notify.h"
#include "vlad/vocabulary.h"

namespace vpr::extractor {

// One instance per process. run() on one thread; stop() from any thread or a signal handler.
class ExtractorService {
 public:
  // Loads the vocabulary and model, creates the DDS entities and the workers' networks, opens the
  // inputs. Throws vpr::Error naming the file, flag or DDS entity that failed.
  explicit ExtractorService(ExtractorOptions options);
  ~ExtractorService();

  // Runs until stop() or `*interrupted` (checked every 100 ms), or, with exit_when_done, until every
  // folder/video frame is encoded, published, acknowledged and (with answers_csv) answered. Then
  // stops the inputs, drains the queue, waits for acknowledgements and answers (finish_timeout_ms),
  // writes answers_csv and prints the summary on stdout. Returns the exit code: 0, or 1 when
  // descriptors were left unacknowledged or queries unanswered. Throws vpr::Error when no matcher
  // appears within wait_matcher_ms for folder/video input.
  int run(const std::atomic<bool>* interrupted = nullptr);
  // Async-signal-safe: only sets a flag.
  void stop() { stop_ = true; }

  const SourceStats& stats() const { return stats_; }
  const std::string& client_id() const { return publisher_->client_id(); }
  std::string Summary() const;

 private:
  void StartInputs(bool live);
  void StopInputs();
  bool FiniteInputsDone() const;
  bool Publish(const Frame& frame, const VladDescriptor& descriptor, std::string* error);
  int Finish();
  void LogStats();

  ExtractorOptions options_;
  Vocabulary vocabulary_;
  ModelSpec spec_;
  std::unique_ptr<PlaceEncoder> encoder_;
  std::vector<FrameInfo> inputs_;  // per input: source id and role (frame fields unused)
  SourceStats stats_;
  FrameQueue queue_;
  dds::Participant participant_;
  std::unique_ptr<DescriptorPublisher> publisher_;
  // With --answers-csv: queries go out through the matcher's client library, which collects their
  // answers (it has its own participant and client id); enrolments still go through publisher_.
  std::unique_ptr<vpr::client::MatcherClient> query_client_;
  AnswerTable answers_;
  QueryParameters query_;
  std::vector<std::unique_ptr<FrameSource>> sources_;
  std::unique_ptr<ExtractionPipeline> pipeline_;
  std::atomic<bool> stop_{false};
  std::chrono::steady_clock::time_point started_;
  std::chrono::steady_clock::time_point last_stats_;
  std::vector<CountersSnapshot> last_snapshot_;
  ServiceNotifier notifier_;  // systemd Type=notify: READY, WATCHDOG from run()'s loops, STOPPING
};

}  // namespace vpr::extractor
