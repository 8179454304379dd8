// The matcher's Prometheus metrics (vpr-matcher --metrics-port P; every metric, with its labels:
// docs/deployment.md, "Metrics"): answers by outcome, rejections by reason, answer latency, the
// database (references, bytes), the journal (bytes, records), checkpoints (duration, changes held
// back, failures), and the request counters the status carries. The endpoint is common/metrics/.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "db/durable_database.h"
#include "db/reference_database.h"
#include "metrics/metrics_endpoint.h"
#include "request_handler.h"
#include "shard_identity.h"

namespace prometheus {
class Counter;
class Gauge;
class Histogram;
template <typename T>
class Family;
}  // namespace prometheus

namespace vpr::matcher {

// What the metrics read at each scrape. Every function must be callable from the exposer's thread.
struct MatcherScrapeSources {
  VocabularyIdentity vocabulary;
  ShardIdentity shard;
  std::function<const ReferenceDatabase&()> database;  // references and memory
  std::function<RequestCounters()> counters;
  std::function<uint64_t()> refused_samples;       // undecodable or over a wire bound, Fast DDS's drops included
  std::function<uint64_t()> refused_participants;  // DDS-Security authentication
  // Journal bytes (header included) and records; empty functions without --database.
  std::function<uint64_t()> journal_bytes, journal_records;
};

// Thread-safety: every method may be called from any thread (prometheus-cpp's metrics are atomic).
class MatcherMetrics {
 public:
  // Starts listening at once, before the database is loaded (a port in use fails the start early;
  // until Serve the endpoint has only the answer and checkpoint families); throws vpr::Error naming
  // the address when it cannot (port in use, bad address).
  MatcherMetrics(const MetricsOptions& options, const std::string& matcher_id);
  ~MatcherMetrics();
  MatcherMetrics(const MatcherMetrics&) = delete;
  MatcherMetrics& operator=(const MatcherMetrics&) = delete;

  // Adds what is read at scrape time, once the database is open. Once only.
  void Serve(MatcherScrapeSources sources);

  // One answer written: its Answer kind (ANSWER_ENROLLED, _MATCHES, _ERROR, _DONE, _MAPPED) and the time from
  // receipt to the write. Counted once written, so a client may hold its answer a moment before the
  // count shows it (tests wait for the count).
  void ObserveAnswer(uint8_t answer_kind, double seconds);
  // One refusal, by RequestStatus::kind.
  void CountRejection(const std::string& reason);
  // One checkpoint, finished or failed (DurableDatabaseOptions::on_checkpoint).
  void ObserveCheckpoint(const CheckpointReport& report);

  // Stops serving (what Serve reads may be destroyed after); the Observe/Count methods go on working.
  void Close() { endpoint_.Close(); }

  const std::string& address() const { return endpoint_.address(); }

 private:
  const std::string matcher_id_;
  MetricsEndpoint endpoint_;
  prometheus::Family<prometheus::Counter>* answers_ = nullptr;
  prometheus::Family<prometheus::Counter>* rejections_ = nullptr;
  prometheus::Family<prometheus::Histogram>* latency_ = nullptr;
  prometheus::Family<prometheus::Histogram>* checkpoint_seconds_ = nullptr;
  prometheus::Family<prometheus::Histogram>* checkpoint_held_ = nullptr;
  prometheus::Family<prometheus::Counter>* checkpoint_failures_ = nullptr;
  prometheus::Gauge* last_checkpoint_failure_ = nullptr;
  prometheus::Gauge* last_checkpoint_ = nullptr;
};

}  // namespace vpr::matcher
