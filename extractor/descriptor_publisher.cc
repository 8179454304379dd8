#include "extractor/descriptor_publisher.h"

#include "Descriptor.h"
#include "DescriptorPubSubTypes.h"
#include "client_id.h"
#include "dds/descriptor_wire.h"
#include "dds/qos.h"
#include "dds/topics.h"
#include "util/log.h"

namespace vpr::extractor {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

class DescriptorPublisher::Listener : public fdds::DataWriterListener {
 public:
  explicit Listener(DescriptorPublisher& owner) : owner_(owner) {}
  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& status) override {
    owner_.OnMatched(status.current_count, status.current_count_change);
  }

 private:
  DescriptorPublisher& owner_;
};

std::string MakeExtractorClientId() { return "vpr-extractor-" + vpr::client::MakeClientId(); }

vpr::msg::Descriptor DescriptorMessage(const FrameInfo& info, const VladDescriptor& descriptor,
                                       const std::string& vocabulary_id, const QueryParameters& query) {
  vpr::msg::Descriptor msg;
  msg.source(info.source);
  msg.frame(info.frame);
  // Floor division, so nanosec stays in [0, 1e9) for stamps before the epoch too.
  int64_t sec = info.stamp_ns / 1000000000, nsec = info.stamp_ns % 1000000000;
  if (nsec < 0) {
    nsec += 1000000000;
    --sec;
  }
  msg.stamp().sec(static_cast<int32_t>(sec));
  msg.stamp().nanosec(static_cast<uint32_t>(nsec));
  msg.vocabulary_id(vocabulary_id);
  msg.role(info.role == Role::kQuery ? vpr::msg::ROLE_QUERY : vpr::msg::ROLE_REFERENCE);
  dds::ToWire(descriptor, msg);
  msg.metadata(info.metadata);
  if (info.role == Role::kQuery) {
    msg.top_k(query.top_k);
    msg.include_sources(query.include_sources);
    msg.exclude_sources(query.exclude_sources);
    msg.exclude_recent_frames(query.exclude_recent_frames);
    msg.exclude_recent_ns(query.exclude_recent_ns);
  }
  return msg;
}

DescriptorPublisher::DescriptorPublisher(dds::Participant& participant, std::string client_id,
                                         std::string vocabulary_id, QueryParameters query)
    : client_id_(std::move(client_id)), vocabulary_id_(std::move(vocabulary_id)), query_(std::move(query)),
      listener_(std::make_unique<Listener>(*this)) {
  fdds::Topic* topic =
      participant.GetTopic(dds::kDescriptorTopic, fdds::TypeSupport(new vpr::msg::DescriptorPubSubType()));
  writer_ = participant.CreateWriter(topic, dds::ReliableWriterQos(), listener_.get());
}

DescriptorPublisher::~DescriptorPublisher() {
  if (writer_ == nullptr) return;
  writer_->set_listener(nullptr);
  // get_publisher() is const in Fast DDS 2.9 although deleting through it is the intended use.
  const_cast<fdds::Publisher*>(writer_->get_publisher())->delete_datawriter(writer_);
}

void DescriptorPublisher::OnMatched(int current_count, int change) {
  {
    std::lock_guard<std::mutex> lock(match_mutex_);
    subscribers_ = current_count;
  }
  matched_cv_.notify_all();
  LogInfo(change > 0 ? "a subscriber (matcher) matched on " : "a subscriber left ", dds::kDescriptorTopic, " (",
          current_count, " matched)");
}

int DescriptorPublisher::subscribers() const {
  std::lock_guard<std::mutex> lock(match_mutex_);
  return subscribers_;
}

uint64_t DescriptorPublisher::published() const {
  std::lock_guard<std::mutex> lock(write_mutex_);
  return next_sequence_ - 1;
}

bool DescriptorPublisher::WaitForSubscriber(std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(match_mutex_);
  return matched_cv_.wait_for(lock, timeout, [&] { return subscribers_ > 0; });
}

bool DescriptorPublisher::WaitForAcknowledgments(std::chrono::milliseconds timeout) {
  const double s = timeout.count() / 1000.0;
  const auto sec = static_cast<int32_t>(s);
  const auto nsec = static_cast<uint32_t>((s - sec) * 1e9);
  return writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(sec, nsec)) == ReturnCode_t::RETCODE_OK;
}

Expected<uint64_t> DescriptorPublisher::Publish(const FrameInfo& info, const VladDescriptor& descriptor) {
  vpr::msg::Descriptor msg = DescriptorMessage(info, descriptor, vocabulary_id_, query_);
  msg.client_id(client_id_);
  std::lock_guard<std::mutex> lock(write_mutex_);
  const uint64_t sequence = next_sequence_;
  msg.sequence_number(sequence);
  // A reliable keep-all writer blocks while its history is full (up to the QoS's max_blocking_time).
  if (!writer_->write(&msg)) {
    return Expected<uint64_t>::Failure(detail::Concat("DDS write on ", dds::kDescriptorTopic, " failed (",
                                                      subscribers(), " subscribers; history full for too long?)"));
  }
  ++next_sequence_;
  return sequence;
}

}  // namespace vpr::extractor
