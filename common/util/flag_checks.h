// Checks of flag values that run while the command line is parsed, so that a bad value fails before
// any work (loading a vocabulary, encoding a folder, creating DDS participants). CLI11 puts the flag
// name in front: "--domain: 250 is outside 0..232".
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace vpr {

// An integer in [lo, hi].
CLI::Validator InRange(long long lo, long long hi);
// One of `names` ("'l2' is not one of global, intra").
CLI::Validator OneOf(const std::vector<std::string>& names);
// A file to write: the folder it goes in exists ("folder '/nonexistent/dir' does not exist").
CLI::Validator OutputFile();
// A folder to write into: it exists, or the nearest part of its path that exists is a folder (it
// is created then).
CLI::Validator OutputFolder();
// A file or folder to read.
CLI::Validator InputFile();
CLI::Validator InputFolder();

}  // namespace vpr
