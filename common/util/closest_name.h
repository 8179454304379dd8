// "Did you mean ...?" for a misspelt flag, config key or subcommand.
#pragma once

#include <string>
#include <vector>

namespace vpr {

// Edit distance counting insertions, deletions, substitutions and swaps of two neighbours as one each
// (optimal string alignment): "precison" -> "precision" is 1, "tpo" -> "top" is 1.
size_t EditDistance(const std::string& a, const std::string& b);

// The candidate nearest to `name` when it is close enough to be a likely typo (distance at most a
// third of the name's length, at least 1, at most 3); ties go to the first. Empty when none is.
std::string ClosestName(const std::string& name, const std::vector<std::string>& candidates);

}  // namespace vpr
