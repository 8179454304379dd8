// --answers-csv: the matcher's answer to each query this run sent, written through the one answers
// CSV format (common/io/answers_csv.h) that `vpr eval --answers` reads. The queries go out through
// the matcher's client library (vpr_matcher_client), whose mailbox keeps the answers carrying its
// client id; this table only remembers which frame each sequence number was and turns the answers
// into records.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "Answer.h"
#include "extractor/descriptor_publisher.h"
#include "io/answers_csv.h"
#include "matcher_client.h"

namespace vpr::extractor {

// The record of `query` answered by `answer`: the query's identity as sent, every match, the
// decision and the sequence result; for an ANSWER_ERROR, the matcher's reason (not answered).
AnswerRecord ToAnswerRecord(const FrameInfo& query, const vpr_msgs::msg::Answer& answer);

// Thread-safe: pipeline workers Record, the service Collects at the end.
class AnswerTable {
 public:
  // A query that was sent as request `sequence_number` of `client`.
  void Record(uint64_t sequence_number, const FrameInfo& query);
  // Takes the answer of every recorded query from `client`, waiting until `deadline` at most.
  // Returns how many have no answer.
  size_t Collect(vpr::client::MatcherClient& client, std::chrono::steady_clock::time_point deadline);
  size_t size() const;

  // Records ordered by the position of their source in `source_order`, then by frame.
  std::vector<AnswerRecord> Records(const std::vector<std::string>& source_order) const;
  // The answers CSV of these records, written atomically. Throws vpr::Error naming the file.
  void WriteCsv(const std::string& path, const std::vector<std::string>& source_order) const;

 private:
  mutable std::mutex mutex_;
  std::map<uint64_t, AnswerRecord> rows_;  // by sequence number
};

}  // namespace vpr::extractor
