#include "extractor/dds_image_source.h"

#include <algorithm>
#include <chrono>
#include <exception>

#include "dds/decode_guard.h"
#include "dds/qos.h"
#include "dds/topics.h"
#include "util/log.h"

namespace vpr::extractor {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

int64_t StampNs(const std_msgs::msg::Header& header) {
  return static_cast<int64_t>(header.stamp().sec()) * 1000000000 + header.stamp().nanosec();
}

int64_t NowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// The part both listeners share: matching and loss reports. Never lets an exception escape into
// the middleware's thread.
class ListenerBase : public fdds::DataReaderListener {
 public:
  ListenerBase(std::string camera, std::string topic, std::atomic<int>& matched, SourceCounters& counters)
      : camera_(std::move(camera)), topic_(std::move(topic)), matched_(matched), counters_(counters) {}

  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& status) override {
    matched_ = status.current_count;
    LogInfo("dds camera '", camera_, "': ", status.current_count_change > 0 ? "matched a publisher" : "publisher left",
            " on ", topic_, " (", status.current_count, " matched)");
  }
  void on_sample_lost(fdds::DataReader*, const fdds::SampleLostStatus& status) override {
    counters_.lost += static_cast<uint64_t>(std::max(0, status.total_count_change));
  }
  void on_requested_incompatible_qos(fdds::DataReader*, const fdds::RequestedIncompatibleQosStatus& s) override {
    LogWarn("dds camera '", camera_, "': a publisher on ", topic_, " has incompatible QoS (policy id ",
            s.last_policy_id, "); its images are not received");
  }

 protected:
  const std::string camera_, topic_;
  std::atomic<int>& matched_;
  SourceCounters& counters_;
};

}  // namespace

template <typename Message>
class DdsImageSource::Listener : public ListenerBase {
 public:
  explicit Listener(DdsImageSource& owner)
      : ListenerBase(owner.name_, owner.topic_, owner.matched_, owner.stats_.at(owner.source_)), owner_(owner) {}
  void on_data_available(fdds::DataReader* reader) override {
    try {
      fdds::SampleInfo info;
      for (;;) {
        Message image;
        if (reader->take_next_sample(&image, &info) != ReturnCode_t::RETCODE_OK) break;
        if (!info.valid_data) continue;
        const int64_t stamp = StampNs(image.header());
        Frame f;
        f.frame_id = image.header().frame_id();
        f.payload = std::move(image);
        owner_.Deliver(std::move(f), stamp, NowNs());
      }
    } catch (const std::exception& e) {
      ProcessLog().WriteRepeated(LogLevel::kWarn, "read error|" + topic_,
                                 "dds camera '" + camera_ + "': error reading " + topic_ + ": " + e.what());
    }
  }

 private:
  DdsImageSource& owner_;
};

DdsImageSource::DdsImageSource(dds::Participant& participant, const InputOptions& input, int source,
                               FrameQueue& queue, SourceStats& stats)
    : participant_(participant),
      name_(input.location),
      topic_(input.DdsTopic()),
      transport_(input.transport),
      source_(source),
      queue_(queue),
      stats_(stats),
      rate_(input.max_rate_hz) {}

DdsImageSource::~DdsImageSource() { Stop(); }

void DdsImageSource::Start() {
  if (reader_ != nullptr) return;
  fdds::Topic* topic = nullptr;
  if (transport_ == Transport::kCompressed) {
    listener_ = std::make_unique<Listener<sensor_msgs::msg::CompressedImage>>(*this);
    topic = participant_.GetTopic(topic_, dds::ReaderType<sensor_msgs::msg::CompressedImage>());
  } else {
    listener_ = std::make_unique<Listener<sensor_msgs::msg::Image>>(*this);
    topic = participant_.GetTopic(topic_, dds::ReaderType<sensor_msgs::msg::Image>());
  }
  reader_ = participant_.CreateReader(topic, dds::ImageReaderQos(), listener_.get());
  LogInfo("dds camera '", name_, "': subscribed to ", topic_, " (",
          transport_ == Transport::kCompressed ? "sensor_msgs/CompressedImage" : "sensor_msgs/Image", ")");
}

void DdsImageSource::Stop() {
  // Listener first, so no new callback starts; the middleware removes the reader under its lock.
  if (reader_ == nullptr) return;
  reader_->set_listener(nullptr);
  const_cast<fdds::Subscriber*>(reader_->get_subscriber())->delete_datareader(reader_);  // const getter
  reader_ = nullptr;
}

void DdsImageSource::Deliver(Frame&& frame, int64_t stamp_ns, int64_t arrival_ns) {
  SourceCounters& c = stats_.at(source_);
  frame.source = source_;
  frame.frame = next_frame_++;
  frame.stamp_ns = stamp_ns;
  c.received++;
  if (!rate_.Keep(stamp_ns, arrival_ns)) {
    c.skipped++;
    return;
  }
  if (!queue_.TryPush(std::move(frame))) c.dropped++;
}

}  // namespace vpr::extractor
