#include "extractor/extraction_pipeline.h"

#include <chrono>
#include <exception>
#include <memory>

#include "util/log.h"

namespace vpr::extractor {

int ResolveWorkers(int requested) {
  if (requested > 0) return requested;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

ExtractionPipeline::ExtractionPipeline(const ModelSpec& spec, const std::string& blob, const PlaceEncoder& encoder,
                                       int workers, FrameQueue& queue, SourceStats& stats,
                                       std::vector<std::string> source_names, Sink sink, Failed failed,
                                       uint64_t max_pixels)
    : encoder_(encoder),
      queue_(queue),
      stats_(stats),
      names_(std::move(source_names)),
      sink_(std::move(sink)),
      failed_(std::move(failed)),
      max_pixels_(max_pixels),
      // Two frames parked per worker: enough for one slow frame not to idle the others.
      order_(names_.size(), 2 * static_cast<size_t>(ResolveWorkers(workers))) {
  const int n = ResolveWorkers(workers);
  networks_.reserve(n);
  for (int i = 0; i < n; ++i) networks_.emplace_back(spec, blob);
}

ExtractionPipeline::~ExtractionPipeline() {
  queue_.Close();
  Join();
}

void ExtractionPipeline::Start() {
  if (!threads_.empty()) return;
  for (auto& net : networks_) threads_.emplace_back([this, &net] { Work(net); });
}

void ExtractionPipeline::Join() {
  for (auto& t : threads_)
    if (t.joinable()) t.join();
}

void ExtractionPipeline::Work(FeatureNetwork& network) {
  for (;;) {
    std::optional<Frame> frame;
    uint64_t place = 0;
    {
      std::lock_guard<std::mutex> lock(pop_mutex_);
      frame = queue_.Pop();
      if (!frame) return;
      place = order_.Take(frame->source);
    }
    Process(network, std::move(*frame), place);
  }
}

namespace {
void LogSkipped(const std::string& source, int64_t frame, const std::string& why) {
  ProcessLog().WriteRepeated(LogLevel::kWarn, source + "|" + why,
                             "source " + source + " frame " + std::to_string(frame) + ": " + why);
}
}  // namespace

void ExtractionPipeline::Process(FeatureNetwork& network, Frame frame, uint64_t place) {
  SourceCounters& c = stats_.at(frame.source);
  const auto start = std::chrono::steady_clock::now();
  const Expected<cv::Mat> image = DecodeFrame(frame, max_pixels_);
  if (!image) {
    c.failed++;
    // Rate-limited per source and reason: a camera that sends only bad frames is one line per 10 s.
    Fail(frame, "skipped: " + image.error());
    order_.Done(frame.source, place, nullptr);  // its place is free: the later frames go on
    return;
  }
  auto encoding = std::make_shared<PlaceEncoding>();  // the signature too: the matcher re-ranks with it (issue 12)
  try {
    *encoding = encoder_.EncodeWithSignature(network.Compute(image.value()));
  } catch (const std::exception& e) {  // vpr::Error or cv::Exception from the network
    c.failed++;
    Fail(frame, std::string("skipped: encoding failed: ") + e.what());
    order_.Done(frame.source, place, nullptr);
    return;
  }
  c.encoded++;
  if (encoded_) encoded_(frame, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  // Parked until the input's earlier frames are handed over, so that this worker can take the next
  // one; without its payload (decoded, no longer needed: a camera's sample is the image itself).
  frame.payload = std::string();
  const int source = frame.source;
  auto parked = std::make_shared<const Frame>(std::move(frame));
  order_.Done(source, place, [this, parked, encoding] { Publish(*parked, *encoding); });
}

void ExtractionPipeline::Publish(const Frame& frame, const PlaceEncoding& encoding) {
  SourceCounters& c = stats_.at(frame.source);
  std::string error;
  bool published = false;
  try {
    published = sink_(frame, encoding, &error);
  } catch (const std::exception& e) {
    error = e.what();
  }
  if (published) {
    c.published++;
  } else {
    c.failed++;
    Fail(frame, "not published: " + error);
  }
}

void ExtractionPipeline::Fail(const Frame& frame, const std::string& reason) {
  LogSkipped(names_[frame.source], frame.frame, reason);
  if (failed_) failed_(frame, reason);
}

}  // namespace vpr::extractor
