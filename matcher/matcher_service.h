// The vpr-matcher service: serves one vocabulary's reference database over DDS. It reads
// enrolments, queries (Descriptors) and commands, each on its own topic, answers each on the answer
// topic, and publishes its status periodically (topics in idl/dds/topics.h, QoS in idl/dds/qos.h,
// docs/dds.md).
#pragma once

#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "Descriptor.h"
#include "database_writer.h"
#include "dds/participant.h"
#include "latency_stats.h"
#include "matcher_metrics.h"
#include "matcher_options.h"
#include "request_handler.h"
#include "sample_signal.h"
#include "util/bounded_queue.h"

namespace vpr::matcher {

// Threads: one dispatcher takes every sample off DDS (woken by SampleSignal) and handles enrolments,
// maps and commands itself, in arrival order; queries go to `threads` workers that search
// concurrently. Each round the dispatcher takes the commands, then every enrolment waiting (applied
// together: one journal sync for all of them, RequestHandler::HandleEnrolments), then the queries
// waiting, then once more the enrolments that arrived meanwhile, and only then queues the queries: a
// query sees every enrolment that reached the matcher before it. One more thread publishes the
// status. run() blocks; stop() may be called from any thread.
class MatcherService {
 public:
  // Loads the vocabulary and the database snapshot (if the file exists), creates the DDS entities.
  // Throws vpr::Error naming the file or DDS entity that failed; a snapshot that is damaged or of
  // another vocabulary is refused and left as it is.
  explicit MatcherService(const MatcherOptions& options);
  ~MatcherService();
  MatcherService(const MatcherService&) = delete;
  MatcherService& operator=(const MatcherService&) = delete;

  // Serves until stop() is called or `*interrupted` becomes true (checked every 50 ms: a signal
  // handler may only set a flag), then stops the threads and saves the database (with --database).
  // Throws vpr::Error when that final save fails.
  void run(const std::atomic<bool>* interrupted = nullptr);
  void stop();

  const RequestHandler& handler() const { return *handler_; }

 private:
  void DispatchLoop();
  void QueryLoop();
  void StatusLoop();
  bool DrainCommands();
  bool DrainEnrolments();
  std::vector<ReceivedDescriptor> TakeQueries();
  void WriteAnswer(vpr_msgs::msg::Answer& answer, Clock::time_point received, bool record_latency);
  void PublishStatus();
  void ServeMetrics();  // the values read at scrape time, once every part exists

  const MatcherOptions options_;
  const Clock::time_point started_;
  VocabularyIdentity vocabulary_;
  // With --metrics-port. Declared before the store, whose checkpoints it observes until the store is
  // gone; its endpoint is closed first thing in the destructor, since a scrape reads the parts below.
  std::unique_ptr<MatcherMetrics> metrics_;
  // In memory without --database (db/memory_store.h), else snapshot + journal (db/durable_database.h).
  std::unique_ptr<ReferenceStore> store_;
  std::unique_ptr<DatabaseWriter> writer_;  // the one way to change it
  std::unique_ptr<RequestHandler> handler_;
  LatencyStats latency_;
  BoundedQueue<ReceivedDescriptor> queries_;

  // Declared before the participant so it outlives the readers it listens to.
  SampleSignal signal_;
  std::unique_ptr<dds::Participant> participant_;
  std::string participant_guid_;  // dds::GuidPrefixText of participant_
  eprosima::fastdds::dds::DataReader* enrolment_reader_ = nullptr;
  eprosima::fastdds::dds::DataReader* query_reader_ = nullptr;
  eprosima::fastdds::dds::DataReader* command_reader_ = nullptr;
  eprosima::fastdds::dds::DataWriter* answer_writer_ = nullptr;
  eprosima::fastdds::dds::DataWriter* status_writer_ = nullptr;

  std::atomic<bool> stopping_{false};  // threads: finish up
  std::mutex run_mutex_;
  std::condition_variable run_cv_;     // stop() and the status period wait on it
  bool stop_requested_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace vpr::matcher
