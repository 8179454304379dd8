#include "extractor/source_stats.h"

#include "util/check.h"

namespace vpr::extractor {

SourceStats::SourceStats(std::vector<std::string> labels) : labels_(std::move(labels)), counters_(labels_.size()) {}

CountersSnapshot SourceStats::Snapshot(int source) const {
  const SourceCounters& c = counters_[source];
  CountersSnapshot s;
  s.received = c.received;
  s.dropped = c.dropped;
  s.lost = c.lost;
  s.failed = c.failed;
  s.encoded = c.encoded;
  s.published = c.published;
  s.skipped = c.skipped;
  return s;
}

std::string SourceStats::Format(const CountersSnapshot& c) {
  return detail::Concat("received ", c.received, ", encoded ", c.encoded, ", published ", c.published, ", dropped ",
                        c.dropped, ", lost ", c.lost, ", failed ", c.failed, ", skipped ", c.skipped);
}

std::string SourceStats::Line(int source) const { return labels_[source] + ": " + Format(Snapshot(source)); }

}  // namespace vpr::extractor
