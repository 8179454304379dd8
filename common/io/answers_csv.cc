#include "io/answers_csv.h"

#include <sstream>

#include "io/input_file.h"
#include "util/check.h"

namespace vpr {

namespace {
constexpr const char* kHeader = "source,frame,reference_id,reference_source,reference_frame,score,known_place,error";

template <typename T>
T ParseField(const std::string& s, const std::string& where, const char* what) {
  try {
    size_t used = 0;
    T v;
    if constexpr (std::is_same_v<T, double>) v = std::stod(s, &used);
    else if constexpr (std::is_same_v<T, uint64_t>) v = std::stoull(s, &used);
    else v = std::stoll(s, &used);
    if (used == s.size()) return v;
  } catch (const std::logic_error&) {
  }
  Fail(where, ": ", what, " '", s, "' is not a number");
}
}  // namespace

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

std::vector<AnswerRecord> ReadAnswersCsv(const std::string& path) {
  const InputFile file(path, "answers file '" + path + "'");
  // The header line is the magic: checked before the file is read whole (and that within a bound).
  const std::string header = kHeader;
  const std::vector<uint8_t> head = file.ReadPrefix(header.size() + 2);
  const std::string first(head.begin(), head.end());
  VPR_CHECK(first.rfind(header, 0) == 0 && (first.size() == header.size() || first[header.size()] == '\n' ||
                                            first.substr(header.size()) == "\r\n"),
            path, ":1: expected the header '", kHeader, "' (a file written by vpr-extractor --answers-csv)");
  constexpr uint64_t kMaxAnswersBytes = uint64_t{4} << 30;  // ~40 million answers
  const std::vector<uint8_t> bytes = file.ReadAll(kMaxAnswersBytes);
  return ParseAnswersCsv(std::string(bytes.begin(), bytes.end()), path);
}

std::vector<AnswerRecord> ParseAnswersCsv(const std::string& text, const std::string& path) {
  std::istringstream in(text);
  std::string line;
  VPR_CHECK(std::getline(in, line) && (line == kHeader || line == std::string(kHeader) + "\r"), path,
            ":1: expected the header '", kHeader, "' (a file written by vpr-extractor --answers-csv)");
  std::vector<AnswerRecord> out;
  for (int line_no = 2; std::getline(in, line); ++line_no) {
    if (line.empty()) continue;
    const std::string where = path + ":" + std::to_string(line_no);
    const std::vector<std::string> f = SplitCsvLine(line);
    VPR_CHECK(f.size() == 8, where, ": expected 8 fields, found ", f.size());
    AnswerRecord r;
    r.source = f[0];
    r.frame = ParseField<int64_t>(f[1], where, "frame");
    r.has_match = !f[2].empty();
    if (r.has_match) {
      r.reference_id = ParseField<uint64_t>(f[2], where, "reference id");
      r.reference_source = f[3];
      r.reference_frame = ParseField<int64_t>(f[4], where, "reference frame");
      r.score = ParseField<double>(f[5], where, "score");
    }
    r.error = f[7];
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace vpr
