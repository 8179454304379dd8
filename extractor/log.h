// One log line at a time on stderr, from any thread (workers, DDS listener threads, the service).
#pragma once

#include <string>

#include "util/check.h"

namespace vpr::extractor {

// Writes "vpr-extractor: <line>\n" with one write under a lock, so lines of threads never interleave.
void LogLine(const std::string& line);

template <typename... Args>
void Log(const Args&... args) {
  LogLine(detail::Concat(args...));
}

}  // namespace vpr::extractor
