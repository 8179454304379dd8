#include "extractor/log.h"

#include <cstdio>
#include <mutex>

namespace vpr::extractor {

void LogLine(const std::string& line) {
  static std::mutex mutex;
  const std::string text = "vpr-extractor: " + line + "\n";
  std::lock_guard<std::mutex> lock(mutex);
  std::fwrite(text.data(), 1, text.size(), stderr);
  std::fflush(stderr);
}

}  // namespace vpr::extractor
