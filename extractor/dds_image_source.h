// DDS camera input: one ROS 2 image topic of one type (InputOptions::DdsTopic, --transport):
// sensor_msgs/Image on rt/<camera>/image_raw or sensor_msgs/CompressedImage on
// rt/<camera>/image_raw/compressed (--dds-camera), or either on any topic (--dds-topic), read with the
// sensor-data QoS (best effort, keep last), so a ROS 2 camera driver feeds the extractor with no
// bridge. Live: a sample over --max-rate is skipped before decoding (RateGate), one that finds the
// pipeline queue full is dropped, both counted; the listener never blocks. Frame number = the index
// of the sample on its topic, in arrival order (skipped ones included); the header stamp is carried
// as the capture time.
#pragma once

#include <atomic>
#include <memory>
#include <string>

#include "dds/participant.h"
#include "extractor/extractor_options.h"
#include "extractor/frame_source.h"
#include "extractor/rate_gate.h"

namespace vpr::extractor {

class DdsImageSource : public FrameSource {
 public:
  // `input`: a --dds-camera or --dds-topic input (its topic, transport and max rate).
  DdsImageSource(dds::Participant& participant, const InputOptions& input, int source, FrameQueue& queue,
                 SourceStats& stats);
  ~DdsImageSource() override;

  // Creates the reader; throws vpr::Error naming the topic that failed.
  void Start() override;
  // Deletes the reader (no listener call runs after it returns).
  void Stop() override;
  bool done() const override { return false; }

  // Publishers currently matched on the topic (tests wait on these).
  int matched() const { return matched_; }

 private:
  // One listener class for both types: it takes every sample of its reader as `Message` (Image or
  // CompressedImage) and delivers it.
  template <typename Message>
  class Listener;
  // Called from the listener for each valid sample (any thread); `arrival_ns`: system clock.
  void Deliver(Frame&& frame, int64_t stamp_ns, int64_t arrival_ns);

  dds::Participant& participant_;
  std::string name_;   // for logs: the camera or topic as given
  std::string topic_;  // the DDS topic read
  Transport transport_;
  int source_;
  FrameQueue& queue_;
  SourceStats& stats_;
  RateGate rate_;
  std::unique_ptr<eprosima::fastdds::dds::DataReaderListener> listener_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  std::atomic<int64_t> next_frame_{0};
  std::atomic<int> matched_{0};
};

}  // namespace vpr::extractor
