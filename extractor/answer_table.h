// --answers-csv: the matcher's answer to each query this run sent, one CSV line per query. The
// queries go out through the matcher's client library (vpr_matcher_client), whose mailbox keeps the
// answers carrying its client id; this table only remembers which frame each sequence number was
// and turns the answers into lines.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "Answer.h"
#include "extractor/descriptor_publisher.h"
#include "matcher_client.h"

namespace vpr::extractor {

// One CSV line: a query and its best match (match fields empty when the matcher found none).
struct AnswerRow {
  FrameInfo query;
  bool answered = false;
  bool has_match = false;
  uint64_t reference_id = 0;
  std::string reference_source;
  int64_t reference_frame = 0;
  float score = 0.f;
  bool known_place = false;
  std::string error;  // the matcher's reason (ANSWER_ERROR), or why there is no answer
};

// The row an answer gives (ANSWER_MATCHES: best match; ANSWER_ERROR: the reason).
AnswerRow ToAnswerRow(const FrameInfo& query, const vpr::msg::Answer& answer);

// Thread-safe: pipeline workers Record, the service Collects at the end.
class AnswerTable {
 public:
  // A query that was sent as request `sequence_number` of `client`.
  void Record(uint64_t sequence_number, const FrameInfo& query);
  // Takes the answer of every recorded query from `client`, waiting until `deadline` at most.
  // Returns how many have no answer.
  size_t Collect(vpr::client::MatcherClient& client, std::chrono::steady_clock::time_point deadline);
  size_t size() const;

  // Rows ordered by the position of their source in `source_order`, then by frame.
  std::vector<AnswerRow> Rows(const std::vector<std::string>& source_order) const;
  // Header + one line per query, written atomically. Throws vpr::Error naming the file.
  void WriteCsv(const std::string& path, const std::vector<std::string>& source_order) const;

 private:
  mutable std::mutex mutex_;
  std::map<uint64_t, AnswerRow> rows_;  // by sequence number
};

// CSV field: quoted (quotes doubled) when it holds a comma, quote or line break.
std::string CsvField(const std::string& s);

}  // namespace vpr::extractor
