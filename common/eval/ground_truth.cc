#include "eval/ground_truth.h"

#include <algorithm>
#include <sstream>

#include "io/input_file.h"
#include "util/check.h"

namespace vpr {

GroundTruth GroundTruth::FromTolerance(int queries, int references, int tolerance) {
  VPR_CHECK(tolerance >= 0, "ground truth: tolerance must be >= 0, got ", tolerance);
  GroundTruth gt;
  gt.correct_.resize(queries);
  for (int q = 0; q < queries; ++q)
    for (int r = std::max(0, q - tolerance); r <= std::min(references - 1, q + tolerance); ++r)
      gt.correct_[q].push_back(r);
  gt.description_ = "frame index +-" + std::to_string(tolerance);
  return gt;
}

GroundTruth GroundTruth::FromFile(const std::string& path, int queries, int references) {
  // Text of a few bytes per query: a file far beyond any traverse is refused before it is read.
  constexpr uint64_t kMaxGroundTruthBytes = uint64_t{1} << 30;
  const std::vector<uint8_t> bytes =
      InputFile(path, "ground truth file '" + path + "'").ReadAll(kMaxGroundTruthBytes);
  std::istringstream in(std::string(bytes.begin(), bytes.end()));
  GroundTruth gt;
  gt.correct_.resize(queries);
  std::string line;
  for (int line_no = 1; std::getline(in, line); ++line_no) {
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream is(line);
    std::vector<long> values;
    std::string tok;
    while (is >> tok) {
      size_t used = 0;
      long v = -1;
      try {
        v = std::stol(tok, &used);
      } catch (const std::logic_error&) {
        used = 0;
      }
      VPR_CHECK(used == tok.size(), path, ":", line_no, ": '", tok, "' is not an integer index");
      values.push_back(v);
    }
    if (values.empty()) continue;
    const long q = values[0];
    VPR_CHECK(q >= 0 && q < queries, path, ":", line_no, ": query index ", q, " outside [0, ", queries, ")");
    for (size_t i = 1; i < values.size(); ++i) {
      VPR_CHECK(values[i] >= 0 && values[i] < references, path, ":", line_no, ": reference index ", values[i],
                " outside [0, ", references, ")");
      gt.correct_[q].push_back(static_cast<int>(values[i]));
    }
  }
  for (auto& c : gt.correct_) {
    std::sort(c.begin(), c.end());
    c.erase(std::unique(c.begin(), c.end()), c.end());
  }
  gt.description_ = "file " + path;
  return gt;
}

bool GroundTruth::IsCorrect(int query, int reference) const {
  const auto& c = correct_[query];
  return std::binary_search(c.begin(), c.end(), reference);
}

}  // namespace vpr
