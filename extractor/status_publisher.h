// The extractor's status on rt/vpr/extractor_status (latched like the matcher's: RELIABLE,
// KEEP_LAST 1, TRANSIENT_LOCAL), so that `vpr status` prints extractors beside matchers
// (docs/dds.md, "Extractor status"). A participant whose DDS-Security permissions do not grant the
// topic goes on without it (logged once): the status is for operators, the descriptors come first.
#pragma once

#include <string>

#include "ExtractorStatus.h"
#include "dds/participant.h"

namespace vpr::extractor {

class StatusPublisher {
 public:
  // Creates the writer on `participant` (before the first request: creation is not thread-safe).
  StatusPublisher(dds::Participant& participant, const std::string& topic_namespace);
  // False when there is no writer (refused at creation) or the write failed.
  bool Publish(const vpr_msgs::msg::ExtractorStatus& status);
  bool available() const { return writer_ != nullptr; }

 private:
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
};

}  // namespace vpr::extractor
