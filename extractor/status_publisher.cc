#include "extractor/status_publisher.h"

#include "dds/decode_guard.h"
#include "dds/qos.h"
#include "dds/topics.h"
#include "util/log.h"

namespace vpr::extractor {

StatusPublisher::StatusPublisher(dds::Participant& participant, const std::string& topic_namespace) {
  const std::string topic = dds::Topics(topic_namespace).extractor_status;
  try {
    eprosima::fastdds::dds::Topic* t =
        participant.GetTopic(topic, dds::WriterType<vpr_msgs::msg::ExtractorStatus>());
    writer_ = participant.CreateWriter(t, dds::StatusWriterQos());
  } catch (const Error& e) {
    LogWarn("no extractor status on ", topic, " (", e.what(), "); the descriptors are sent as usual");
    writer_ = nullptr;
  }
}

bool StatusPublisher::Publish(const vpr_msgs::msg::ExtractorStatus& status) {
  if (!writer_) return false;
  vpr_msgs::msg::ExtractorStatus copy = status;  // write() takes a non-const sample
  return writer_->write(&copy);
}

}  // namespace vpr::extractor
