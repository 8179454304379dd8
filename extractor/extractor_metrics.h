// The extractor's Prometheus metrics (vpr-extractor --metrics-port P; every metric with its labels:
// docs/deployment.md, "Metrics"): per input (labels source, role) the frames at each stage and the
// outcome of each, encode and answer latency; the requests sent and re-sent, the delivery window's
// and the queue's occupancy. The endpoint is common/metrics/.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "delivery_report.h"
#include "delivery_window.h"
#include "extractor/frame_message.h"
#include "extractor/frame_source.h"
#include "extractor/source_stats.h"
#include "metrics/metrics_endpoint.h"

namespace prometheus {
class Counter;
class Histogram;
template <typename T>
class Family;
}  // namespace prometheus

namespace vpr::extractor {

using client::DeliveryWindow;
using client::FrameInfo;
using client::FrameOutcome;
using client::Outcome;

// Thread-safety: every method may be called from any thread (prometheus-cpp's metrics are atomic).
class ExtractorMetrics {
 public:
  // `inputs`: each input's source id and role, in command-line order (the index of Frame::source).
  // Listens at once; throws vpr::Error naming the address when it cannot.
  ExtractorMetrics(const MetricsOptions& options, const std::vector<FrameInfo>& inputs);
  ~ExtractorMetrics();
  ExtractorMetrics(const ExtractorMetrics&) = delete;
  ExtractorMetrics& operator=(const ExtractorMetrics&) = delete;

  // Adds what is read at scrape time; each must outlive Close(). Once only.
  void Serve(const SourceStats& stats, const DeliveryWindow& window, int max_in_flight, const FrameQueue& queue);
  // Stops serving (what Serve reads may be destroyed after); the other methods go on working.
  void Close() { endpoint_.Close(); }

  // Input `input` encoded a frame in `seconds` (decode, network, regions and VLAD).
  void ObserveEncoded(int input, double seconds);
  // A frame's fate is known (the delivery window resolved it, or it failed before it could be sent).
  void CountOutcome(const FrameOutcome& outcome);

  const std::string& address() const { return endpoint_.address(); }

 private:
  MetricsEndpoint endpoint_;
  const std::vector<FrameInfo> inputs_;
  std::map<std::string, size_t> input_of_source_;
  prometheus::Family<prometheus::Counter>* outcomes_ = nullptr;
  prometheus::Family<prometheus::Histogram>* encode_ = nullptr;
  prometheus::Family<prometheus::Histogram>* answer_ = nullptr;
};

}  // namespace vpr::extractor
