#include "extractor/video_source.h"

#include <chrono>
#include <filesystem>

#include "util/check.h"
#include "util/log.h"

namespace vpr::extractor {

VideoSource::VideoSource(const std::string& location, bool device, int source, FrameQueue& queue, SourceStats& stats)
    : location_(location), device_(device), source_(source), queue_(queue), stats_(stats) {
  const bool opened = device ? capture_.open(std::stoi(location)) : capture_.open(location);
  VPR_CHECK(opened && capture_.isOpened(), "cannot open ", device ? "camera device " : "video file '", location,
            device ? "" : "'", " with OpenCV (missing, unsupported codec, or no permission)");
}

void VideoSource::Start() {
  if (!thread_.joinable()) thread_ = std::thread([this] { Run(); });
}

void VideoSource::Stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void VideoSource::Run() {
  for (int64_t index = 0; !stop_; ++index) {
    cv::Mat image;  // a fresh Mat each time: the queued frame must own its pixels
    bool got = false;
    try {
      got = capture_.read(image);
    } catch (const cv::Exception& e) {
      LogWarn(device_ ? "camera device " : "video ", location_, ": read failed at frame ", index, ": ", e.what());
    }
    if (!got || image.empty()) {
      if (device_) LogWarn("camera device ", location_, ": no more frames after ", index, " (disconnected?)");
      break;
    }
    Frame f;
    f.source = source_;
    f.frame = index;
    f.frame_id = device_ ? "camera" + location_ : std::filesystem::path(location_).filename().string();
    if (device_) {
      f.stamp_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                       std::chrono::system_clock::now().time_since_epoch()).count();
    } else {
      f.stamp_ns = static_cast<int64_t>(capture_.get(cv::CAP_PROP_POS_MSEC) * 1e6);  // since the video's start
    }
    f.payload = std::move(image);
    if (device_) {
      stats_.at(source_).received++;
      if (!queue_.TryPush(std::move(f))) stats_.at(source_).dropped++;
    } else {
      if (!queue_.Push(std::move(f))) break;
      stats_.at(source_).received++;
    }
  }
  done_ = true;
}

}  // namespace vpr::extractor
