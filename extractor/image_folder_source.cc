#include "extractor/image_folder_source.h"

#include <cstdio>
#include <filesystem>

#include "io/image_folder.h"

namespace vpr::extractor {

std::string FileMetadata(const std::string& path) {
  std::string out = "{\"file\":\"";
  for (const char ch : std::filesystem::path(path).filename().string()) {
    if (ch == '"' || ch == '\\') {
      out += '\\';
      out += ch;
    } else if (static_cast<unsigned char>(ch) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", ch);
      out += buf;
    } else {
      out += ch;
    }
  }
  return out + "\"}";
}

ImageFolderSource::ImageFolderSource(const std::string& dir, int source, FrameQueue& queue, SourceStats& stats)
    : files_(ListImages(dir)), source_(source), queue_(queue), stats_(stats) {}

void ImageFolderSource::Start() {
  if (!thread_.joinable()) thread_ = std::thread([this] { Run(); });
}

void ImageFolderSource::Stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void ImageFolderSource::Run() {
  for (size_t i = 0; i < files_.size() && !stop_; ++i) {
    Frame f;
    f.source = source_;
    f.frame = static_cast<int64_t>(i);
    f.metadata = FileMetadata(files_[i]);
    f.frame_id = std::filesystem::path(files_[i]).filename().string();
    f.payload = files_[i];
    if (!queue_.Push(std::move(f))) break;  // closed: the service is stopping
    stats_.at(source_).received++;
  }
  done_ = true;
}

}  // namespace vpr::extractor
