// Per-input counters of the extractor, for the periodic log line and the final summary. Every frame
// an input delivers ends in exactly one of: encoded (and then published or failed to publish),
// failed (unreadable or malformed), dropped (live input only: the queue was full), skipped (DDS
// input only: over its --max-rate, never decoded).
#pragma once

#include <atomic>
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

namespace vpr::extractor {

struct SourceCounters {
  std::atomic<uint64_t> received{0};   // frames the input delivered
  std::atomic<uint64_t> dropped{0};    // live input: not queued because the pipeline was full
  std::atomic<uint64_t> lost{0};       // DDS cameras: samples the middleware reported lost before delivery
  std::atomic<uint64_t> failed{0};     // decode, forward or publish failed (logged with the reason)
  std::atomic<uint64_t> encoded{0};    // descriptors computed
  std::atomic<uint64_t> published{0};  // descriptors written to the descriptor topic
  std::atomic<uint64_t> skipped{0};    // DDS inputs: over --max-rate, not decoded (keyframing, not a loss)
};

struct CountersSnapshot {
  uint64_t received = 0, dropped = 0, lost = 0, failed = 0, encoded = 0, published = 0;
  uint64_t skipped = 0;
};

// Thread-safe: counters are atomics; the set of sources is fixed at construction.
class SourceStats {
 public:
  // `labels`: one per input, e.g. "day_left (folder, reference)".
  explicit SourceStats(std::vector<std::string> labels);

  SourceCounters& at(int source) { return counters_[source]; }
  const SourceCounters& at(int source) const { return counters_[source]; }
  int size() const { return static_cast<int>(labels_.size()); }
  CountersSnapshot Snapshot(int source) const;

  // "day_left (folder, reference): received 200, encoded 200, published 200, dropped 0, lost 0, failed 0,
  // skipped 0"
  std::string Line(int source) const;
  static std::string Format(const CountersSnapshot& c);

 private:
  std::vector<std::string> labels_;
  std::deque<SourceCounters> counters_;  // deque: atomics are neither copyable nor movable
};

}  // namespace vpr::extractor
