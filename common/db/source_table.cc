#include "db/source_table.h"

namespace vpr {

SourceIndex SourceTable::Intern(const std::string& name) {
  const auto it = index_.find(name);
  if (it != index_.end()) return it->second;
  const auto index = static_cast<SourceIndex>(names_.size());
  names_.push_back(name);
  try {
    index_.emplace(name, index);
  } catch (...) {
    names_.pop_back();  // keep the two containers in step if the map cannot grow
    throw;
  }
  return index;
}

SourceIndex SourceTable::Find(const std::string& name) const {
  const auto it = index_.find(name);
  return it == index_.end() ? -1 : it->second;
}

std::vector<char> SourceTable::Allowed(const SearchParams& params) const {
  std::vector<char> allowed(names_.size(), params.include_sources.empty() ? 1 : 0);
  for (const std::string& name : params.include_sources) {
    const SourceIndex i = Find(name);
    if (i >= 0) allowed[i] = 1;
  }
  // Exclusion wins over inclusion: a source named in both lists is filtered out.
  for (const std::string& name : params.exclude_sources) {
    const SourceIndex i = Find(name);
    if (i >= 0) allowed[i] = 0;
  }
  return allowed;
}

}  // namespace vpr
