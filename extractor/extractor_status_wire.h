// The extractor's counters -> the wire's vpr_msgs::msg::ExtractorStatus (rt/vpr/extractor_status,
// StatusWriterQos: latched like the matcher's status). The seam for publishing it: a status thread
// builds this every period and writes it on Topics(ns).extractor_status with a
// dds::WriterType<vpr_msgs::msg::ExtractorStatus>() writer; `vpr status` prints what it hears.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ExtractorStatus.h"
#include "extractor/frame_message.h"
#include "extractor/source_stats.h"

namespace vpr::extractor {

// Per input (source id and role of `inputs`, counters of `stats` at the same index): received, encoded,
// published, dropped, lost, failed; `rates_hz` (encoded per second recently, one per input, or
// empty: 0), `last_errors`, `confirmed` (frames the matcher's answer stored or answered) and
// `rejected` (refused by the matcher) as given, one per input, or empty (""/0). At most the wire's 64
// inputs.
vpr_msgs::msg::ExtractorStatus ExtractorStatusMessage(const std::string& client_id, uint64_t uptime_ms,
                                                      const std::vector<FrameInfo>& inputs, const SourceStats& stats,
                                                      const std::vector<float>& rates_hz = {},
                                                      const std::vector<std::string>& last_errors = {},
                                                      const std::vector<uint64_t>& confirmed = {},
                                                      const std::vector<uint64_t>& rejected = {});

}  // namespace vpr::extractor
