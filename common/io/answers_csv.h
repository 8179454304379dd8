// Reading the query answers that `vpr-extractor --answers-csv` writes, so that `vpr eval --answers`
// scores a run of the services exactly as it scores an offline evaluation.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace vpr {

// One line: "source,frame,reference_id,reference_source,reference_frame,score,known_place,error".
struct AnswerRecord {
  std::string source;
  int64_t frame = 0;
  bool has_match = false;
  uint64_t reference_id = 0;
  std::string reference_source;
  int64_t reference_frame = 0;
  double score = 0.0;
  std::string error;
};

// Throws vpr::Error naming file and line for a malformed line or a wrong header.
// The header line is checked before the file is read whole.
std::vector<AnswerRecord> ReadAnswersCsv(const std::string& path);
// The same from the file's text in memory; `path` names it in errors.
std::vector<AnswerRecord> ParseAnswersCsv(const std::string& text, const std::string& path);

// Splits one CSV line into fields (RFC 4180 quoting: "a,b" and doubled quotes).
std::vector<std::string> SplitCsvLine(const std::string& line);

}  // namespace vpr
