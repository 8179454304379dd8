// vpr-matcher's command line: every flag bound to a MatcherOptions field (whose in-class defaults
// --help shows), the DDS flags through dds::AddDdsFlags, and MatcherOptions::Check once parsed.
#pragma once

#include <CLI/CLI.hpp>

#include "matcher_options.h"

namespace vpr::matcher {

void AddMatcherFlags(CLI::App& app, MatcherOptions* options);

}  // namespace vpr::matcher
