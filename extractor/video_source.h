// Video input through cv::VideoCapture: a video file (every frame, never dropped: the reader waits
// for queue space) or a camera device (live: a frame that finds the queue full is dropped and
// counted, so the pipeline always works on recent frames). Frame number = index of the frame read.
#pragma once

#include <atomic>
#include <opencv2/videoio.hpp>
#include <string>
#include <thread>

#include "extractor/frame_source.h"

namespace vpr::extractor {

class VideoSource : public FrameSource {
 public:
  // `device`: false = `location` is a video file, true = a camera device number. Opens it now;
  // throws vpr::Error naming it when OpenCV cannot.
  VideoSource(const std::string& location, bool device, int source, FrameQueue& queue, SourceStats& stats);
  ~VideoSource() override { Stop(); }

  void Start() override;
  void Stop() override;
  bool done() const override { return done_; }

 private:
  void Run();
  std::string location_;
  bool device_;
  int source_;
  FrameQueue& queue_;
  SourceStats& stats_;
  cv::VideoCapture capture_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> done_{false};
};

}  // namespace vpr::extractor
