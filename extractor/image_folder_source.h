// Folder input: every image file of a folder in file-name order, frame number = index in that order.
// Never drops: the reader thread waits for queue space. Files are only listed here; reading and
// decoding happen on the pipeline workers (a corrupt file fails there, counted, and is skipped).
#pragma once

#include <atomic>
#include <string>
#include <thread>
#include <vector>

#include "extractor/frame_source.h"

namespace vpr::extractor {

class ImageFolderSource : public FrameSource {
 public:
  // Lists the folder now; throws vpr::Error when it is missing or holds no image.
  ImageFolderSource(const std::string& dir, int source, FrameQueue& queue, SourceStats& stats);
  ~ImageFolderSource() override { Stop(); }

  void Start() override;
  void Stop() override;
  bool done() const override { return done_; }
  size_t size() const { return files_.size(); }

 private:
  void Run();
  std::vector<std::string> files_;
  int source_;
  FrameQueue& queue_;
  SourceStats& stats_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> done_{false};
};

// {"file":"<name>"} with JSON escaping: the metadata of folder frames.
std::string FileMetadata(const std::string& path);

}  // namespace vpr::extractor
