// The DDS ends of the extractor's integration tests, in the shape of Fast DDS's PubSubReader:
// a descriptor subscriber standing in for the matcher (optionally answering queries like one), and a
// ROS 2 camera publisher. Both wait on matched status and on samples, with timeouts, never by sleeping.
#pragma once

#include <chrono>
#include <condition_variable>
#include <fastdds/dds/topic/TopicDescription.hpp>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "dds/decode_guard.h"
#include "dds/participant.h"
#include "dds/qos.h"
#include "dds/topics.h"

namespace vpr::extractor_testing {

namespace fdds = eprosima::fastdds::dds;
using Millis = std::chrono::milliseconds;

// Receives every Descriptor on rt/vpr/enrolments and rt/vpr/queries. With `answer` set it also
// publishes, for each descriptor, the Answer that function returns (a fake matcher), and answers
// every ping (a Descriptor of kind PING, or a Command) with ANSWER_DONE (the client library's
// handshake pings before it sends).
class DescriptorSink : public fdds::DataReaderListener {
 public:
  using AnswerFn = std::function<vpr_msgs::msg::Answer(const vpr_msgs::msg::Descriptor&)>;

  // A matcher that stores every enrolment (reference id = the request's sequence number) and answers
  // every query with no match: what an extractor needs to confirm its frames.
  static vpr_msgs::msg::Answer StoreEverything(const vpr_msgs::msg::Descriptor& d) {
    vpr_msgs::msg::Answer a;
    a.client_id(d.client_id());
    a.sequence_number(d.sequence_number());
    a.source(d.source());
    a.frame(d.frame());
    a.kind(d.kind() == vpr_msgs::msg::KIND_QUERY ? vpr_msgs::msg::ANSWER_MATCHES : vpr_msgs::msg::ANSWER_ENROLLED);
    if (d.kind() != vpr_msgs::msg::KIND_QUERY) a.reference_id(d.sequence_number());
    return a;
  }

  explicit DescriptorSink(int domain, AnswerFn answer = StoreEverything)
      : participant_(dds::DdsOptions{domain, "", "loopback"}, "extractor-test-sink"), answer_(std::move(answer)) {
    const dds::TopicNames topics = dds::Topics();
    if (answer_) {
      fdds::Topic* t = participant_.GetTopic(topics.answers, dds::WriterType<vpr_msgs::msg::Answer>());
      answer_writer_ = participant_.CreateWriter(t, dds::ReliableWriterQos());
      fdds::Topic* c = participant_.GetTopic(topics.commands, dds::ReaderType<vpr_msgs::msg::Command>());
      command_reader_ = participant_.CreateReader(c, dds::ReliableReaderQos(dds::kCommandReaderSamples), this);
    }
    for (const std::string& name : {topics.enrolments, topics.queries}) {
      fdds::Topic* t = participant_.GetTopic(name, dds::ReaderType<vpr_msgs::msg::Descriptor>());
      readers_.push_back(participant_.CreateReader(t, dds::ReliableReaderQos(dds::kEnrolmentReaderSamples), this));
    }
  }
  ~DescriptorSink() override {
    for (fdds::DataReader* r : readers_) r->set_listener(nullptr);
    if (command_reader_) command_reader_->set_listener(nullptr);
  }

  bool UsesProfileTransportsOnly() const { return participant_.UsesProfileTransportsOnly(); }

  // Waits until `n` descriptors arrived; false at the deadline.
  bool BlockFor(size_t n, Millis timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return received_.size() >= n; });
  }
  // Waits until a writer of the extractor matched one of the descriptor readers.
  bool WaitDiscovery(Millis timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] {
      for (const auto& [reader, n] : matched_)
        if (n > 0) return true;
      return false;
    });
  }
  std::vector<vpr_msgs::msg::Descriptor> Received() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return received_;
  }
  // The topic the descriptor of `sequence_number` arrived on ("" when none did).
  std::string TopicOf(uint64_t sequence_number) const {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = topic_of_.find(sequence_number);
    return it == topic_of_.end() ? "" : it->second;
  }

  void on_data_available(fdds::DataReader* reader) override {
    if (reader == command_reader_) {
      vpr_msgs::msg::Command c;
      fdds::SampleInfo info;
      while (reader->take_next_sample(&c, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        vpr_msgs::msg::Answer a;
        a.client_id(c.client_id());
        a.sequence_number(c.sequence_number());
        a.kind(vpr_msgs::msg::ANSWER_DONE);
        answer_writer_->write(&a);
      }
      return;
    }
    vpr_msgs::msg::Descriptor d;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&d, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (d.kind() == vpr_msgs::msg::KIND_PING) {
        if (answer_) {
          vpr_msgs::msg::Answer a;
          a.client_id(d.client_id());
          a.sequence_number(d.sequence_number());
          a.kind(vpr_msgs::msg::ANSWER_DONE);
          answer_writer_->write(&a);
        }
        continue;
      }
      if (answer_) {
        vpr_msgs::msg::Answer a = answer_(d);
        answer_writer_->write(&a);
      }
      std::lock_guard<std::mutex> lock(mutex_);
      received_.push_back(d);
      topic_of_[d.sequence_number()] = reader->get_topicdescription()->get_name();
      cv_.notify_all();
    }
  }
  void on_subscription_matched(fdds::DataReader* reader, const fdds::SubscriptionMatchedStatus& s) override {
    if (reader == command_reader_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    matched_[reader] = s.current_count;
    cv_.notify_all();
  }

 private:
  dds::Participant participant_;
  AnswerFn answer_;
  fdds::DataWriter* answer_writer_ = nullptr;
  std::vector<fdds::DataReader*> readers_;  // enrolments, queries
  fdds::DataReader* command_reader_ = nullptr;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<vpr_msgs::msg::Descriptor> received_;
  std::map<uint64_t, std::string> topic_of_;  // by sequence number
  std::map<fdds::DataReader*, int> matched_;
};

// A ROS 2 camera: sensor_msgs/Image on rt/<camera>/image_raw and CompressedImage on
// rt/<camera>/image_raw/compressed, as image_transport publishes both, or on any two DDS topics
// (reliable writers, or best effort as most camera drivers publish; the extractor reads best effort).
class CameraPublisher : public fdds::DataWriterListener {
 public:
  CameraPublisher(int domain, const std::string& camera, bool reliable = true)
      : CameraPublisher(domain, dds::ImageTopic(camera), dds::CompressedImageTopic(camera), reliable) {}
  CameraPublisher(int domain, const std::string& raw_topic, const std::string& compressed_topic, bool reliable = true)
      : participant_(dds::DdsOptions{domain, "", "loopback"}, "extractor-test-camera") {
    fdds::Topic* raw = participant_.GetTopic(raw_topic, dds::WriterType<sensor_msgs::msg::Image>());
    fdds::Topic* compressed =
        participant_.GetTopic(compressed_topic, dds::WriterType<sensor_msgs::msg::CompressedImage>());
    raw_ = participant_.CreateWriter(raw, dds::ImageWriterQos(reliable), this);
    compressed_ = participant_.CreateWriter(compressed, dds::ImageWriterQos(reliable), this);
  }
  ~CameraPublisher() override {
    raw_->set_listener(nullptr);
    compressed_->set_listener(nullptr);
  }

  // Waits until the raw writer matched `raw` readers and the compressed one `compressed` readers.
  bool WaitDiscovery(Millis timeout, int raw = 1, int compressed = 1) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return matched_[raw_] >= raw && matched_[compressed_] >= compressed; });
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
