// Interned source names (robot / camera ids) of a store, and the per-query source filter built on
// them: a search tests a small integer per reference instead of comparing strings.
#pragma once

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "db/reference_database.h"

namespace vpr {

using SourceIndex = int32_t;

// Thread-safety: none of its own; the owning store's lock makes const calls concurrent-safe.
// Names are never forgotten (a source whose references were all removed keeps its index): the
// table stays as small as the number of distinct sources ever enrolled.
class SourceTable {
 public:
  // Index of `name`, adding it when new.
  SourceIndex Intern(const std::string& name);
  // Index of `name`, or -1 when never seen.
  SourceIndex Find(const std::string& name) const;
  size_t size() const { return names_.size(); }
  // The name of index `i` (0 <= i < size()).
  const std::string& Name(SourceIndex i) const { return names_[static_cast<size_t>(i)]; }

  // allowed[i] != 0 when source i passes the filter of `params`: in include_sources (or that list
  // is empty) and not in exclude_sources. Names never seen are ignored.
  std::vector<char> Allowed(const SearchParams& params) const;

 private:
  std::unordered_map<std::string, SourceIndex> index_;
  std::vector<std::string> names_;
};

}  // namespace vpr
