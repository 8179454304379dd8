// Which reference frames are correct matches for each query.
#pragma once

#include <string>
#include <vector>

namespace vpr {

class GroundTruth {
 public:
  // Frame-index rule (Gardens Point style): reference r is correct for query i when |r - i| <= tolerance.
  static GroundTruth FromTolerance(int queries, int references, int tolerance);
  // File: one line per query that has correct references, "QUERY_INDEX REF_INDEX [REF_INDEX ...]"
  // (0-based; commas or spaces; '#' starts a comment). Queries not listed have none. Indices are
  // checked against the traverse sizes.
  static GroundTruth FromFile(const std::string& path, int queries, int references);

  bool IsCorrect(int query, int reference) const;
  bool HasAnyCorrect(int query) const { return !correct_[query].empty(); }
  const std::vector<int>& Correct(int query) const { return correct_[query]; }
  int queries() const { return static_cast<int>(correct_.size()); }
  const std::string& description() const { return description_; }

 private:
  std::vector<std::vector<int>> correct_;  // sorted reference indices per query
  std::string description_;
};

}  // namespace vpr
