// The extractor's worker pool: decode -> forward pass -> regions and VLAD, one frame per worker at a
// time, so that while one worker runs the network another does regions/VLAD of the previous frame
// and a single stream keeps every core busy. Each worker owns its FeatureNetwork (not thread-safe);
// the PlaceEncoder is shared (immutable). Workers finish frames in any order, but each input's
// encoded frames reach the sink in queue (frame) order (extractor/frame_order.h), whatever the
// worker count.
#pragma once

#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "cnn/feature_network.h"
#include "cnn/model_spec.h"
#include "extractor/frame_order.h"
#include "extractor/frame_source.h"
#include "pipeline/place_encoder.h"

namespace vpr::extractor {

class ExtractionPipeline {
 public:
  // Called on a worker thread for each encoded frame (its descriptor and region signature), one input's
  // frames one at a time and in queue order; returns false (with `error` set) when it could not be
  // published. Must be thread-safe.
  using Sink = std::function<bool(const Frame& frame, const PlaceEncoding& encoding, std::string* error)>;
  // Called on a worker thread for each frame that failed (unreadable, not encodable, or the sink
  // refused it), with the reason logged. Must be thread-safe.
  using Failed = std::function<void(const Frame& frame, const std::string& reason)>;

  // Loads `workers` copies of the network now, on this thread, so a bad model fails before any
  // frame is read. workers = 0: one per core. Frames larger than `max_pixels` fail undecoded.
  ExtractionPipeline(const ModelSpec& spec, const std::string& blob, const PlaceEncoder& encoder, int workers,
                     FrameQueue& queue, SourceStats& stats, std::vector<std::string> source_names, Sink sink,
                     Failed failed = nullptr, uint64_t max_pixels = kDefaultMaxPixels);
  ~ExtractionPipeline();

  // Called on a worker thread with the seconds each encoded frame took (decode, network, regions
  // and VLAD; not its wait in the queue): the metrics. Set before Start(); must be thread-safe.
  using Encoded = std::function<void(const Frame& frame, double seconds)>;
  void OnEncoded(Encoded encoded) { encoded_ = std::move(encoded); }

  void Start();
  // Returns once the queue is closed and drained and every worker has finished its last frame.
  void Join();
  int workers() const { return static_cast<int>(networks_.size()); }

 private:
  void Work(FeatureNetwork& network);
  void Process(FeatureNetwork& network, Frame frame, uint64_t place);
  void Publish(const Frame& frame, const PlaceEncoding& encoding);
  void Fail(const Frame& frame, const std::string& reason);

  std::vector<FeatureNetwork> networks_;
  const PlaceEncoder& encoder_;
  FrameQueue& queue_;
  SourceStats& stats_;
  std::vector<std::string> names_;
  Sink sink_;
  Failed failed_;
  Encoded encoded_;
  const uint64_t max_pixels_;
  std::mutex pop_mutex_;  // a frame's place in its input's order is taken with its pop
  FrameOrder order_;
  std::vector<std::thread> threads_;
};

// Number of workers `requested` gives (0 = hardware concurrency, at least 1).
int ResolveWorkers(int requested);

}  // namespace vpr::extractor
