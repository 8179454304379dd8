#include "dds/middleware_log.h"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <fastdds/dds/log/Log.hpp>
#include <memory>
#include <mutex>

namespace vpr::dds {

namespace {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

std::atomic<uint64_t> g_oversized{0};

const char* KindName(fdds::Log::Kind kind) {
  switch (kind) {
    case fdds::Log::Kind::Error:
      return "Error";
    case fdds::Log::Kind::Warning:
      return "Warning";
    case fdds::Log::Kind::Info:
      return "Info";
  }
  return "?";
}

class Consumer : public fdds::LogConsumer {
 public:
  void Consume(const fdds::Log::Entry& entry) override {
    const char* category = entry.context.category ? entry.context.category : "";
    if (entry.message.find("is larger than the history payload size") != std::string::npos) {
      const uint64_t n = ++g_oversized;
      // A flood of oversized samples must not flood the log: one line per second at most.
      const Clock::time_point now = Clock::now();
      if (now < next_oversized_line_) return;
      next_oversized_line_ = now + std::chrono::seconds(1);
      std::fprintf(stderr, "vpr: Fast DDS dropped a sample larger than its type's maximum (%llu so far): %s\n",
                   static_cast<unsigned long long>(n), entry.message.c_str());
      return;
    }
    std::fprintf(stderr, "%s [%s %s] %s\n", entry.timestamp.c_str(), category, KindName(entry.kind),
                 entry.message.c_str());
  }

 private:
  Clock::time_point next_oversized_line_{};  // only the log thread calls Consume
};

}  // namespace

void RouteMiddlewareLog() {
  static std::once_flag once;
  std::call_once(once, [] {
    fdds::Log::ClearConsumers();
    fdds::Log::RegisterConsumer(std::make_unique<Consumer>());
  });
}

uint64_t OversizedSamplesDropped() { return g_oversized.load(); }

}  // namespace vpr::dds
