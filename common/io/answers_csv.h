// The answers file of a run of the services: `vpr-extractor --answers-csv` writes it, `vpr eval
// --answers` reads it back and scores it exactly as an offline evaluation (docs/formats.md,
// "Answers CSV"). One line per query and match (rank 1 = best); a query without a match, or without
// an answer, has one line with the match columns empty. Query-level columns repeat on each line.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace vpr {

// One matching reference of a query, as the matcher answered it.
struct AnswerMatchRecord {
  uint64_t reference_id = 0;
  std::string source;
  int64_t frame = 0;
  int64_t stamp_ns = 0;
  std::string frame_id;
  double score = 0.0;     // the final score (the order of the matches)
  double cosine = 0.0;    // the VLAD cosine
  uint32_t inliers = 0;   // spatial re-ranking's agreeing regions (0: not re-ranked)
};

// One query and its answer.
struct AnswerRecord {
  // The query: its source, frame, stamp (ns since the epoch) and frame_id.
  std::string source;
  int64_t frame = 0;
  int64_t stamp_ns = 0;
  std::string frame_id;
  std::vector<AnswerMatchRecord> matches;  // best first
  // The decision, when the query was answered (empty columns otherwise).
  bool answered = false;
  bool known_place = false;
  std::string decided_on;    // "cosine" | "reranked" | "margin" | "sequence" | "sequence-margin"
  double decision_value = 0.0;
  double threshold = 0.0;
  double margin = 0.0;
  bool reranked = false;     // the scores are re-ranked
  // A map request (vpr-extractor --role map): the matcher also decided whether to enrol the frame.
  bool map_request = false;
  bool enrolled = false;     // with map_request: the frame was enrolled (not a known place, or --enrol all)
  // Sequence matching; the columns are empty unless sequence_valid.
  bool sequence_valid = false;
  uint64_t sequence_reference_id = 0;
  std::string sequence_reference_source;
  int64_t sequence_reference_frame = 0;
  double sequence_score = 0.0;
  double sequence_margin = 0.0;
  uint32_t sequence_length = 0;
  std::string error;  // the matcher's reason (ANSWER_ERROR), or "no answer"; empty when answered
};

// The header line (column names), for readers and tests.
const std::string& AnswersCsvHeader();

// Writes `records` in their order, atomically (temp file + rename); throws vpr::Error naming the file.
void WriteAnswersCsv(const std::string& path, const std::vector<AnswerRecord>& records);

// Throws vpr::Error naming file and line for a malformed line, a wrong header (naming the older
// 8-column format when it is that), or a query's lines out of rank order. The header line is
// checked before the file is read whole.
std::vector<AnswerRecord> ReadAnswersCsv(const std::string& path);
// The same from the file's text in memory; `path` names it in errors.
std::vector<AnswerRecord> ParseAnswersCsv(const std::string& text, const std::string& path);

// One CSV field: quoted (quotes doubled) when it holds a comma, quote or line break.
std::string CsvField(const std::string& s);
// Splits one CSV line into fields (RFC 4180 quoting: "a,b" and doubled quotes).
std::vector<std::string> SplitCsvLine(const std::string& line);

}  // namespace vpr
