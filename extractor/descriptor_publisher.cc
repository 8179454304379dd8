#include "extractor/descriptor_publisher.h"

#include "client_id.h"
#include "dds/decode_guard.h"
#include "dds/qos.h"
#include "util/log.h"

namespace vpr::extractor {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

class DescriptorPublisher::Listener : public fdds::DataWriterListener {
 public:
  Listener(DescriptorPublisher& owner, Writer& writer) : owner_(owner), writer_(writer) {}
  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& status) override {
    owner_.OnMatched(writer_, status.current_count, status.current_count_change);
  }

 private:
  DescriptorPublisher& owner_;
  Writer& writer_;
};

std::string MakeExtractorClientId() { return "vpr-extractor-" + vpr::client::MakeClientId(); }

client::ReferenceFields FieldsOf(const FrameInfo& info) {
  client::ReferenceFields f;
  f.source = info.source;
  f.frame = info.frame;
  f.stamp_ns = info.stamp_ns;
  f.frame_id = info.frame_id;
  f.metadata = info.metadata;
  return f;
}

vpr_msgs::msg::Descriptor FrameMessage(const FrameInfo& info, const VladDescriptor& descriptor,
                                       const std::string& vocabulary_id, const client::QueryOptions& query) {
  return info.role == Role::kQuery ? client::QueryMessage(descriptor, vocabulary_id, query, FieldsOf(info))
                                   : client::EnrolmentMessage(descriptor, vocabulary_id, FieldsOf(info));
}

DescriptorPublisher::DescriptorPublisher(dds::Participant& participant, const dds::TopicNames& topics,
                                         std::string client_id, std::string vocabulary_id,
                                         client::QueryOptions query, bool enrolments, bool queries)
    : client_id_(std::move(client_id)), vocabulary_id_(std::move(vocabulary_id)), query_(std::move(query)) {
  auto add = [&](const std::string& topic) {
    auto w = std::make_unique<Writer>();
    w->topic = topic;
    w->listener = std::make_unique<Listener>(*this, *w);
    // The extractor only writes descriptors: slots sized by each sample (dds/decode_guard.h).
    fdds::Topic* t = participant.GetTopic(topic, dds::WriterType<vpr_msgs::msg::Descriptor>());
    w->writer = participant.CreateWriter(t, dds::ReliableWriterQos(), w->listener.get());
    writers_.push_back(std::move(w));
    return writers_.back().get();
  };
  if (enrolments) enrolments_ = add(topics.enrolments);
  if (queries) queries_ = add(topics.queries);
}

DescriptorPublisher::~DescriptorPublisher() {
  for (auto& w : writers_) {
    w->writer->set_listener(nullptr);
    // get_publisher() is const in Fast DDS 2.9 although deleting through it is the intended use.
    const_cast<fdds::Publisher*>(w->writer->get_publisher())->delete_datawriter(w->writer);
  }
}

void DescriptorPublisher::OnMatched(Writer& writer, int current_count, int change) {
  {
    std::lock_guard<std::mutex> lock(match_mutex_);
    writer.subscribers = current_count;
  }
  matched_cv_.notify_all();
  LogInfo(change > 0 ? "a subscriber (matcher) matched on " : "a subscriber left ", writer.topic, " (", current_count,
          " matched)");
}

int DescriptorPublisher::subscribers() const {
  std::lock_guard<std::mutex> lock(match_mutex_);
  int fewest = writers_.empty() ? 0 : writers_.front()->subscribers;
  for (const auto& w : writers_) fewest = std::min(fewest, w->subscribers);
  return fewest;
}

std::string DescriptorPublisher::TopicsWritten() const {
  std::string s;
  for (const auto& w : writers_) s += (s.empty() ? "" : " and ") + w->topic;
  return s;
}

uint64_t DescriptorPublisher::published() const {
  std::lock_guard<std::mutex> lock(write_mutex_);
  return next_sequence_ - 1;
}

bool DescriptorPublisher::WaitForSubscriber(std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(match_mutex_);
  return matched_cv_.wait_for(lock, timeout, [&] {
    for (const auto& w : writers_)
      if (w->subscribers == 0) return false;
    return true;
  });
}

bool DescriptorPublisher::WaitForAcknowledgments(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (const auto& w : writers_) {
    const double s = std::max<double>(
        0, std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count());
    const auto sec = static_cast<int32_t>(s);
    const auto nsec = static_cast<uint32_t>((s - sec) * 1e9);
    if (w->writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(sec, nsec)) != ReturnCode_t::RETCODE_OK)
      return false;
  }
  return true;
}

Expected<uint64_t> DescriptorPublisher::Publish(const FrameInfo& info, const VladDescriptor& descriptor) {
  Writer* w = info.role == Role::kQuery ? queries_ : enrolments_;
  if (w == nullptr)
    return Expected<uint64_t>::Failure(detail::Concat("no writer for the role ", ToString(info.role),
                                                      " (the publisher was made for other roles)"));
  vpr_msgs::msg::Descriptor msg = FrameMessage(info, descriptor, vocabulary_id_, query_);
  msg.client_id(client_id_);
  std::lock_guard<std::mutex> lock(write_mutex_);
  const uint64_t sequence = next_sequence_;
  msg.sequence_number(sequence);
  // A reliable keep-all writer blocks while its history is full (up to the QoS's max_blocking_time).
  dds::SetLastWriteRefusal("");
  if (!w->writer->write(&msg)) {
    const std::string why = dds::LastWriteRefusal();
    return Expected<uint64_t>::Failure(
        why.empty() ? detail::Concat("DDS write on ", w->topic, " failed (", subscribers(),
                                     " subscribers; history full for too long?)")
                    : detail::Concat("refused by the wire's bounds: ", why));
  }
  ++next_sequence_;
  return sequence;
}

}  // namespace vpr::extractor
