// The DDS ends of the extractor's integration tests, in the shape of Fast DDS's PubSubReader:
// a descriptor subscriber standing in for the matcher (optionally answering queries like one), and a
// ROS 2 camera publisher. Both wait on matched status and on samples, with timeouts, never by sleeping.
#pragma once

#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "Answer.h"
#include "AnswerPubSubTypes.h"
#include "Command.h"
#include "CommandPubSubTypes.h"
#include "CompressedImage.h"
#include "CompressedImagePubSubTypes.h"
#include "Descriptor.h"
#include "DescriptorPubSubTypes.h"
#include "Image.h"
#include "ImagePubSubTypes.h"
#include "dds/participant.h"
#include "dds/qos.h"
#include "dds/topics.h"

namespace vpr::extractor_testing {

namespace fdds = eprosima::fastdds::dds;
using Millis = std::chrono::milliseconds;

// Receives every Descriptor on rt/vpr/descriptors. With `answer` set it also publishes, for each
// descriptor, the Answer that function returns (a fake matcher), and answers every Command with
// ANSWER_DONE (the client library's handshake pings before it sends).
class DescriptorSink : public fdds::DataReaderListener {
 public:
  using AnswerFn = std::function<vpr::msg::Answer(const vpr::msg::Descriptor&)>;

  explicit DescriptorSink(int domain, AnswerFn answer = nullptr)
      : participant_(dds::DdsOptions{domain, "", "loopback"}, "extractor-test-sink"), answer_(std::move(answer)) {
    if (answer_) {
      fdds::Topic* t = participant_.GetTopic(dds::kAnswerTopic, fdds::TypeSupport(new vpr::msg::AnswerPubSubType()));
      answer_writer_ = participant_.CreateWriter(t, dds::ReliableWriterQos());
      fdds::Topic* c = participant_.GetTopic(dds::kCommandTopic, fdds::TypeSupport(new vpr::msg::CommandPubSubType()));
      command_reader_ = participant_.CreateReader(c, dds::ReliableReaderQos(), this);
    }
    fdds::Topic* t =
        participant_.GetTopic(dds::kDescriptorTopic, fdds::TypeSupport(new vpr::msg::DescriptorPubSubType()));
    reader_ = participant_.CreateReader(t, dds::ReliableReaderQos(), this);
  }
  ~DescriptorSink() override {
    reader_->set_listener(nullptr);
    if (command_reader_) command_reader_->set_listener(nullptr);
  }

  bool UsesProfileTransportsOnly() const { return participant_.UsesProfileTransportsOnly(); }

  // Waits until `n` descriptors arrived; false at the deadline.
  bool BlockFor(size_t n, Millis timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return received_.size() >= n; });
  }
  // Waits until the writer of the extractor matched this reader.
  bool WaitDiscovery(Millis timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return matched_ > 0; });
  }
  std::vector<vpr::msg::Descriptor> Received() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return received_;
  }

  void on_data_available(fdds::DataReader* reader) override {
    if (reader == command_reader_) {
      vpr::msg::Command c;
      fdds::SampleInfo info;
      while (reader->take_next_sample(&c, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        vpr::msg::Answer a;
        a.client_id(c.client_id());
        a.sequence_number(c.sequence_number());
        a.kind(vpr::msg::ANSWER_DONE);
        answer_writer_->write(&a);
      }
      return;
    }
    vpr::msg::Descriptor d;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&d, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (answer_) {
        vpr::msg::Answer a = answer_(d);
        answer_writer_->write(&a);
      }
      std::lock_guard<std::mutex> lock(mutex_);
      received_.push_back(d);
      cv_.notify_all();
    }
  }
  void on_subscription_matched(fdds::DataReader* reader, const fdds::SubscriptionMatchedStatus& s) override {
    if (reader == command_reader_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    matched_ = s.current_count;
    cv_.notify_all();
  }

 private:
  dds::Participant participant_;
  AnswerFn answer_;
  fdds::DataWriter* answer_writer_ = nullptr;
  fdds::DataReader* reader_ = nullptr;
  fdds::DataReader* command_reader_ = nullptr;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<vpr::msg::Descriptor> received_;
  int matched_ = 0;
};

// A ROS 2 camera: sensor_msgs/Image on rt/<camera>/image_raw and CompressedImage on
// rt/<camera>/image_raw/compressed (reliable writers; the extractor reads best effort).
class CameraPublisher : public fdds::DataWriterListener {
 public:
  CameraPublisher(int domain, const std::string& camera)
      : participant_(dds::DdsOptions{domain, "", "loopback"}, "extractor-test-camera") {
    fdds::Topic* raw =
        participant_.GetTopic(dds::ImageTopic(camera), fdds::TypeSupport(new sensor_msgs::msg::ImagePubSubType()));
    fdds::Topic* compressed = participant_.GetTopic(
        dds::CompressedImageTopic(camera), fdds::TypeSupport(new sensor_msgs::msg::CompressedImagePubSubType()));
    raw_ = participant_.CreateWriter(raw, dds::ImageWriterQos(true), this);
    compressed_ = participant_.CreateWriter(compressed, dds::ImageWriterQos(true), this);
  }
  ~CameraPublisher() override {
    raw_->set_listener(nullptr);
    compressed_->set_listener(nullptr);
  }

  // Waits until both writers matched a reader.
  bool WaitDiscovery(Millis timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return matched_[raw_] > 0 && matched_[compressed_] > 0; });
  }
  bool Publish(sensor_msgs::msg::Image& image) { return raw_->write(&image); }
  bool Publish(sensor_msgs::msg::CompressedImage& image) { return compressed_->write(&image); }

  void on_publication_matched(fdds::DataWriter* writer, const fdds::PublicationMatchedStatus& s) override {
    std::lock_guard<std::mutex> lock(mutex_);
    matched_[writer] = s.current_count;
    cv_.notify_all();
  }

 private:
  dds::Participant participant_;
  fdds::DataWriter* raw_ = nullptr;
  fdds::DataWriter* compressed_ = nullptr;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::map<fdds::DataWriter*, int> matched_;
};

}  // namespace vpr::extractor_testing
