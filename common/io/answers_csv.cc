#include "io/answers_csv.h"

#include <cstdio>
#include <sstream>

#include "io/atomic_file.h"
#include "io/input_file.h"
#include "util/check.h"

namespace vpr {

namespace {

// The format before query stamps, frame ids and the decision were written (one line per query).
constexpr const char* kOldHeader = "source,frame,reference_id,reference_source,reference_frame,score,known_place,error";
// The format before each match's cosine and inliers and the answer's threshold and reranked flag.
constexpr const char* kWireV1Header =
    "source,frame,stamp_ns,frame_id,rank,reference_id,reference_source,reference_frame,reference_stamp_ns,"
    "reference_frame_id,score,known_place,decided_on,decision_value,margin,sequence_valid,sequence_reference_id,"
    "sequence_reference_source,sequence_reference_frame,sequence_score,sequence_margin,sequence_length,error";

// The format before map requests (vpr-extractor --role map) said whether they enrolled.
constexpr const char* kDecisionsHeader =
    "source,frame,stamp_ns,frame_id,rank,reference_id,reference_source,reference_frame,reference_stamp_ns,"
    "reference_frame_id,score,cosine,inliers,known_place,decided_on,decision_value,threshold,margin,reranked,"
    "sequence_valid,sequence_reference_id,sequence_reference_source,sequence_reference_frame,sequence_score,"
    "sequence_margin,sequence_length,error";

enum Column {
  kSource, kFrame, kStampNs, kFrameId, kRank, kReferenceId, kReferenceSource, kReferenceFrame, kReferenceStampNs,
  kReferenceFrameId, kScore, kCosine, kInliers, kKnownPlace, kDecidedOn, kDecisionValue, kThreshold, kMargin,
  kReranked, kEnrolled, kSequenceValid, kSequenceReferenceId,
  kSequenceReferenceSource, kSequenceReferenceFrame, kSequenceScore, kSequenceMargin, kSequenceLength, kError,
  kColumns
};

template <typename T>
T ParseField(const std::string& s, const std::string& where, const char* what) {
  try {
    size_t used = 0;
    T v;
    if constexpr (std::is_same_v<T, double>) v = std::stod(s, &used);
    else if constexpr (std::is_same_v<T, uint64_t>) v = std::stoull(s, &used);
    else v = std::stoll(s, &used);
    // (std::stoull takes "-1" as 2^64 - 1: a sign is refused for unsigned columns.)
    if (used == s.size() && !(std::is_same_v<T, uint64_t> && s.find('-') != std::string::npos)) return v;
  } catch (const std::logic_error&) {
  }
  Fail(where, ": ", what, " '", s, "' is not a number");
}

bool ParseFlag(const std::string& s, const std::string& where, const char* what) {
  VPR_CHECK(s == "0" || s == "1", where, ": ", what, " '", s, "' is not 0 or 1");
  return s == "1";
}

std::string Number(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.9g", v);  // round-trips a float exactly
  return b;
}

void AppendLine(std::string& text, const AnswerRecord& r, const AnswerMatchRecord* m, size_t rank) {
  std::vector<std::string> f(kColumns);
  f[kSource] = CsvField(r.source);
  f[kFrame] = std::to_string(r.frame);
  f[kStampNs] = std::to_string(r.stamp_ns);
  f[kFrameId] = CsvField(r.frame_id);
  if (m) {
    f[kRank] = std::to_string(rank);
    f[kReferenceId] = std::to_string(m->reference_id);
    f[kReferenceSource] = CsvField(m->source);
    f[kReferenceFrame] = std::to_string(m->frame);
    f[kReferenceStampNs] = std::to_string(m->stamp_ns);
    f[kReferenceFrameId] = CsvField(m->frame_id);
    f[kScore] = Number(m->score);
    f[kCosine] = Number(m->cosine);
    f[kInliers] = std::to_string(m->inliers);
  }
  if (r.answered) {
    f[kKnownPlace] = r.known_place ? "1" : "0";
    f[kDecidedOn] = CsvField(r.decided_on);
    f[kDecisionValue] = Number(r.decision_value);
    f[kThreshold] = Number(r.threshold);
    f[kMargin] = Number(r.margin);
    f[kReranked] = r.reranked ? "1" : "0";
    if (r.map_request) f[kEnrolled] = r.enrolled ? "1" : "0";
    f[kSequenceValid] = r.sequence_valid ? "1" : "0";
  }
  if (r.sequence_valid) {
    f[kSequenceReferenceId] = std::to_string(r.sequence_reference_id);
    f[kSequenceReferenceSource] = CsvField(r.sequence_reference_source);
    f[kSequenceReferenceFrame] = std::to_string(r.sequence_reference_frame);
    f[kSequenceScore] = Number(r.sequence_score);
    f[kSequenceMargin] = Number(r.sequence_margin);
    f[kSequenceLength] = std::to_string(r.sequence_length);
  }
  f[kError] = CsvField(r.answered ? r.error : (r.error.empty() ? "no answer" : r.error));
  for (int c = 0; c < kColumns; ++c) text += (c ? "," : "") + f[c];
  text += "\n";
}

void CheckHeaderLine(std::string line, const std::string& path) {
  if (!line.empty() && line.back() == '\r') line.pop_back();
  VPR_CHECK(line != kOldHeader, path, ":1: this is the older answers format (8 columns, before vpr_msgs wire "
                                      "version 1); write it again with this vpr-extractor --answers-csv");
  VPR_CHECK(line != kWireV1Header, path,
            ":1: this answers file has no cosine and inliers columns (written before re-ranking in the "
            "services); write it again with this vpr-extractor --answers-csv");
  VPR_CHECK(line != kDecisionsHeader, path,
            ":1: this answers file has no enrolled column (written before --role map); write it again with this "
            "vpr-extractor --answers-csv");
  VPR_CHECK(line == AnswersCsvHeader(), path, ":1: expected the header '", AnswersCsvHeader(),
            "' (a file written by vpr-extractor --answers-csv)");
}

}  // namespace

const std::string& AnswersCsvHeader() {
  static const std::string h =
      "source,frame,stamp_ns,frame_id,rank,reference_id,reference_source,reference_frame,reference_stamp_ns,"
      "reference_frame_id,score,cosine,inliers,known_place,decided_on,decision_value,threshold,margin,reranked,"
      "enrolled,sequence_valid,sequence_reference_id,sequence_reference_source,sequence_reference_frame,sequence_score,"
      "sequence_margin,sequence_length,error";
  return h;
}

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (const char ch : s) out += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return out + "\"";
}

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        fields.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else if (c != '\r') {
      fields.back() += c;
    }
  }
  return fields;
}

void WriteAnswersCsv(const std::string& path, const std::vector<AnswerRecord>& records) {
  std::string text = AnswersCsvHeader() + "\n";
  for (const AnswerRecord& r : records) {
    if (r.matches.empty()) AppendLine(text, r, nullptr, 0);
    for (size_t i = 0; i < r.matches.size(); ++i) AppendLine(text, r, &r.matches[i], i + 1);
  }
  WriteFileAtomically(path, std::vector<uint8_t>(text.begin(), text.end()));
}

std::vector<AnswerRecord> ReadAnswersCsv(const std::string& path) {
  const InputFile file(path, "answers file '" + path + "'");
  // The header line is the magic: checked before the file is read whole (and that within a bound).
  const std::vector<uint8_t> head = file.ReadPrefix(AnswersCsvHeader().size() + 2);
  const std::string first(head.begin(), head.end());
  VPR_CHECK(!first.empty(), path, ": empty (expected the header '", AnswersCsvHeader(), "')");
  CheckHeaderLine(first.substr(0, first.find('\n')), path);
  constexpr uint64_t kMaxAnswersBytes = uint64_t{4} << 30;  // ~40 million answers
  const std::vector<uint8_t> bytes = file.ReadAll(kMaxAnswersBytes);
  return ParseAnswersCsv(std::string(bytes.begin(), bytes.end()), path);
}

std::vector<AnswerRecord> ParseAnswersCsv(const std::string& text, const std::string& path) {
  std::istringstream in(text);
  std::string line;
  VPR_CHECK(std::getline(in, line), path, ": empty (expected the header '", AnswersCsvHeader(), "')");
  CheckHeaderLine(line, path);
  std::vector<AnswerRecord> out;
  for (int line_no = 2; std::getline(in, line); ++line_no) {
    if (line.empty() || line == "\r") continue;
    const std::string where = path + ":" + std::to_string(line_no);
    const std::vector<std::string> f = SplitCsvLine(line);
    VPR_CHECK(f.size() == kColumns, where, ": expected ", int{kColumns}, " fields, found ", f.size());
    AnswerRecord r;
    r.source = f[kSource];
    r.frame = ParseField<int64_t>(f[kFrame], where, "frame");
    r.stamp_ns = ParseField<int64_t>(f[kStampNs], where, "stamp_ns");
    r.frame_id = f[kFrameId];
    size_t rank = 0;
    if (!f[kRank].empty()) {
      rank = static_cast<size_t>(ParseField<uint64_t>(f[kRank], where, "rank"));
      VPR_CHECK(rank >= 1, where, ": rank 0 (ranks count from 1)");
      AnswerMatchRecord m;
      m.reference_id = ParseField<uint64_t>(f[kReferenceId], where, "reference id");
      m.source = f[kReferenceSource];
      m.frame = ParseField<int64_t>(f[kReferenceFrame], where, "reference frame");
      m.stamp_ns = ParseField<int64_t>(f[kReferenceStampNs], where, "reference stamp_ns");
      m.frame_id = f[kReferenceFrameId];
      m.score = ParseField<double>(f[kScore], where, "score");
      m.cosine = ParseField<double>(f[kCosine], where, "cosine");
      m.inliers = static_cast<uint32_t>(ParseField<uint64_t>(f[kInliers], where, "inliers"));
      r.matches.push_back(std::move(m));
    }
    // A query's further matches continue the record of its first line.
    if (rank > 1) {
      VPR_CHECK(!out.empty() && out.back().source == r.source && out.back().frame == r.frame &&
                    out.back().matches.size() + 1 == rank,
                where, ": match of rank ", rank, " of query '", r.source, "' frame ", r.frame,
                " does not follow its rank ", rank - 1);
      out.back().matches.push_back(std::move(r.matches.front()));
      continue;
    }
    r.answered = !f[kKnownPlace].empty();
    if (r.answered) {
      r.known_place = ParseFlag(f[kKnownPlace], where, "known_place");
      r.decided_on = f[kDecidedOn];
      r.decision_value = ParseField<double>(f[kDecisionValue], where, "decision value");
      r.threshold = ParseField<double>(f[kThreshold], where, "threshold");
      r.margin = ParseField<double>(f[kMargin], where, "margin");
      r.reranked = ParseFlag(f[kReranked], where, "reranked");
      r.map_request = !f[kEnrolled].empty();
      if (r.map_request) r.enrolled = ParseFlag(f[kEnrolled], where, "enrolled");
      r.sequence_valid = ParseFlag(f[kSequenceValid], where, "sequence_valid");
    }
    if (r.sequence_valid) {
      r.sequence_reference_id = ParseField<uint64_t>(f[kSequenceReferenceId], where, "sequence reference id");
      r.sequence_reference_source = f[kSequenceReferenceSource];
      r.sequence_reference_frame = ParseField<int64_t>(f[kSequenceReferenceFrame], where, "sequence reference frame");
      r.sequence_score = ParseField<double>(f[kSequenceScore], where, "sequence score");
      r.sequence_margin = ParseField<double>(f[kSequenceMargin], where, "sequence margin");
      r.sequence_length = static_cast<uint32_t>(ParseField<uint64_t>(f[kSequenceLength], where, "sequence length"));
    }
    r.error = f[kError];
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace vpr
