// DDS camera input: ROS 2 sensor_msgs/Image on rt/<camera>/image_raw and sensor_msgs/CompressedImage
// on rt/<camera>/image_raw/compressed, read with the sensor-data QoS (best effort, keep last), so a
// ROS 2 camera driver feeds the extractor with no bridge. Live: a sample that finds the pipeline
// queue full is dropped and counted; the listener never blocks. Frame number = a per-camera counter
// over both topics, in arrival order; the header stamp is carried as the capture time.
#pragma once

#include <atomic>
#include <memory>
#include <string>

#include "dds/participant.h"
#include "extractor/frame_source.h"

namespace vpr::extractor {

class DdsImageSource : public FrameSource {
 public:
  DdsImageSource(dds::Participant& participant, const std::string& camera, int source, FrameQueue& queue,
                 SourceStats& stats);
  ~DdsImageSource() override;

  // Creates the two readers; throws vpr::Error naming the topic that failed.
  void Start() override;
  // Deletes the readers (no listener call runs after it returns).
  void Stop() override;
  bool done() const override { return false; }

  // Publishers currently matched on the raw / compressed topic (tests wait on these).
  int matched_raw() const { return matched_raw_; }
  int matched_compressed() const { return matched_compressed_; }

 private:
  // One listener class for both topics: it takes every sample of its reader as `Message` (Image or
  // CompressedImage) and delivers it.
  template <typename Message>
  class Listener;
  // Called from the listeners for each valid sample (any thread).
  void Deliver(Frame&& frame, int64_t stamp_ns);
  int64_t NextFrame() { return next_frame_++; }

  dds::Participant& participant_;
  std::string camera_;
  int source_;
  FrameQueue& queue_;
  SourceStats& stats_;
  std::unique_ptr<eprosima::fastdds::dds::DataReaderListener> raw_listener_;
  std::unique_ptr<eprosima::fastdds::dds::DataReaderListener> compressed_listener_;
  eprosima::fastdds::dds::DataReader* raw_reader_ = nullptr;
  eprosima::fastdds::dds::DataReader* compressed_reader_ = nullptr;
  std::atomic<int64_t> next_frame_{0};
  std::atomic<int> matched_raw_{0};
  std::atomic<int> matched_compressed_{0};
};

}  // namespace vpr::extractor
