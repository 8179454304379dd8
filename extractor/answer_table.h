// --answers-csv: the matcher's answer to each query this run sent, written through the one answers
// CSV format (common/io/answers_csv.h) that `vpr eval --answers` reads. The delivery window
// (matcher/client/delivery_window.h) hands each query's answer, or its absence, over as it is known.
#pragma once

#include <mutex>
#include <string>
#include <vector>

#include "Answer.h"
#include "extractor/frame_message.h"
#include "io/answers_csv.h"

namespace vpr::extractor {

// The record of `query` answered by `answer`: the query's identity as sent, every match, the
// decision and the sequence result; for an ANSWER_ERROR, the matcher's reason (not answered).
AnswerRecord ToAnswerRecord(const FrameInfo& query, const vpr_msgs::msg::Answer& answer);
// The record of a query that got no answer (`error` says why).
AnswerRecord UnansweredRecord(const FrameInfo& query, const std::string& error);

// Thread-safe: the delivery window adds, the service writes at the end.
class AnswerTable {
 public:
  void Add(AnswerRecord record);
  size_t size() const;

  // Records ordered by the position of their source in `source_order`, then by frame.
  std::vector<AnswerRecord> Records(const std::vector<std::string>& source_order) const;
  // The answers CSV of these records, written atomically. Throws vpr::Error naming the file.
  void WriteCsv(const std::string& path, const std::vector<std::string>& source_order) const;

 private:
  mutable std::mutex mutex_;
  std::vector<AnswerRecord> rows_;  // as resolved
};

}  // namespace vpr::extractor
