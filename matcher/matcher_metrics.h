// The matcher's Prometheus metrics (vpr-matcher --metrics-port P; docs/deployment.md, "Metrics"):
// answers by outcome, rejections by reason, the answer latency as a histogram, and the database
// size, served at http://ADDRESS:P/metrics by prometheus-cpp (Debian prometheus-cpp-dev: a
// maintained exposer and text format instead of a hand-written HTTP server).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

namespace prometheus {
class Counter;
class Exposer;
class Histogram;
class Registry;
template <typename T>
class Family;
}  // namespace prometheus

namespace vpr::matcher {

struct MetricsOptions {
  int port = 0;                      // --metrics-port: TCP port of the /metrics endpoint; 0 = off
  std::string bind = "127.0.0.1";    // --metrics-bind: address it listens on (0.0.0.0: every interface)
  void Check() const;
};

// Thread-safety: every method may be called from any thread (prometheus-cpp's metrics are atomic).
class MatcherMetrics {
 public:
  // Starts listening; throws vpr::Error naming the address when it cannot (port in use, bad address).
  // `database_size` is read at each scrape (references held now).
  MatcherMetrics(const MetricsOptions& options, const std::string& matcher_id, std::function<uint64_t()> database_size);
  ~MatcherMetrics();
  MatcherMetrics(const MatcherMetrics&) = delete;
  MatcherMetrics& operator=(const MatcherMetrics&) = delete;

  // One answer written: its Answer kind (ANSWER_ENROLLED, _MATCHES, _ERROR, _DONE) and the time from
  // receipt to the write.
  void ObserveAnswer(uint8_t answer_kind, double seconds);
  // One refusal, by RequestStatus::kind.
  void CountRejection(const std::string& reason);

  const std::string& address() const { return address_; }

 private:
  std::string address_;
  std::shared_ptr<prometheus::Registry> registry_;
  std::shared_ptr<class DatabaseSizeCollectable> database_;
  std::unique_ptr<prometheus::Exposer> exposer_;
  prometheus::Family<prometheus::Counter>* answers_ = nullptr;
  prometheus::Family<prometheus::Counter>* rejections_ = nullptr;
  prometheus::Family<prometheus::Histogram>* latency_ = nullptr;
};

}  // namespace vpr::matcher
