#include "extractor/answer_table.h"

#include <algorithm>
#include <cstdio>

#include "io/byte_io.h"
#include "query_answer.h"

namespace vpr::extractor {

AnswerRow ToAnswerRow(const FrameInfo& query, const vpr::msg::Answer& answer) {
  AnswerRow row;
  row.query = query;
  row.answered = true;
  if (answer.kind() == vpr::msg::ANSWER_ERROR) {
    row.error = answer.error().empty() ? "matcher error" : answer.error();
  } else if (answer.kind() == vpr::msg::ANSWER_MATCHES) {
    row.known_place = answer.known_place();
    if (!answer.matches().empty()) {
      const vpr::msg::Match& best = answer.matches().front();
      row.has_match = true;
      row.reference_id = best.reference_id();
      row.reference_source = best.source();
      row.reference_frame = best.frame();
      row.score = best.score();
    }
  } else {
    row.error = "unexpected answer kind " + vpr::client::AnswerKindName(answer.kind());
  }
  return row;
}

void AnswerTable::Record(uint64_t sequence_number, const FrameInfo& query) {
  std::lock_guard<std::mutex> lock(mutex_);
  rows_[sequence_number].query = query;
}

size_t AnswerTable::Collect(vpr::client::MatcherClient& client, std::chrono::steady_clock::time_point deadline) {
  std::map<uint64_t, FrameInfo> pending;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [seq, row] : rows_)
      if (!row.answered) pending[seq] = row.query;
  }
  size_t missing = 0;
  for (const auto& [seq, query] : pending) {
    const auto left = std::max(std::chrono::milliseconds(0), std::chrono::duration_cast<std::chrono::milliseconds>(
                                                                 deadline - std::chrono::steady_clock::now()));
    AnswerRow row;
    try {
      row = ToAnswerRow(query, client.WaitAnswer(seq, left));
    } catch (const vpr::Error&) {  // no answer by the deadline
      row.query = query;
      row.error = "no answer";
      ++missing;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    rows_[seq] = row;
  }
  return missing;
}

size_t AnswerTable::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return rows_.size();
}

std::vector<AnswerRow> AnswerTable::Rows(const std::vector<std::string>& source_order) const {
  std::vector<AnswerRow> out;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [seq, row] : rows_) out.push_back(row);
  }
  auto rank = [&](const std::string& s) {
    return std::find(source_order.begin(), source_order.end(), s) - source_order.begin();
  };
  std::stable_sort(out.begin(), out.end(), [&](const AnswerRow& a, const AnswerRow& b) {
    const auto ra = rank(a.query.source), rb = rank(b.query.source);
    return ra != rb ? ra < rb : a.query.frame < b.query.frame;
  });
  return out;
}

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (const char ch : s) out += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return out + "\"";
}

void AnswerTable::WriteCsv(const std::string& path, const std::vector<std::string>& source_order) const {
  std::string text = "source,frame,reference_id,reference_source,reference_frame,score,known_place,error\n";
  for (const AnswerRow& r : Rows(source_order)) {
    text += CsvField(r.query.source) + "," + std::to_string(r.query.frame) + ",";
    if (r.has_match) {
      char score[32];
      std::snprintf(score, sizeof score, "%.9g", r.score);  // round-trips a float exactly
      text += std::to_string(r.reference_id) + "," + CsvField(r.reference_source) + "," +
              std::to_string(r.reference_frame) + "," + score + ",";
    } else {
      text += ",,,,";
    }
    text += std::string(r.answered && r.error.empty() ? (r.known_place ? "1" : "0") : "") + ",";
    text += CsvField(r.answered ? r.error : (r.error.empty() ? "no answer" : r.error)) + "\n";
  }
  WriteFileAtomically(path, std::vector<uint8_t>(text.begin(), text.end()));
}

}  // namespace vpr::extractor
