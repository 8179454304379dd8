#include "matcher_options.h"

#include <cmath>

#include "request_validation.h"
#include "util/check.h"

namespace vpr::matcher {

void MatcherOptions::Check() const {
  VPR_CHECK(!vocabulary_path.empty(), "--vocab FILE is required (the vocabulary the descriptors are made with)");
  VPR_CHECK(!matcher_id.empty(), "--id must not be empty");
  VPR_CHECK(top_k >= 1 && static_cast<uint32_t>(top_k) <= kMaxTopK, "--top-k must be in [1, ", kMaxTopK, "], got ",
            top_k);
  VPR_CHECK(std::isfinite(new_place_threshold), "--threshold must be a finite number");
  VPR_CHECK(status_period_ms >= 10 && status_period_ms <= 3600 * 1000,
            "--status-period-ms must be in [10, 3600000], got ", status_period_ms);
  VPR_CHECK(threads >= 1 && threads <= 256, "--threads must be in [1, 256], got ", threads);
  VPR_CHECK(search_threads >= 0, "--search-threads must be >= 0 (0 = all cores), got ", search_threads);
  VPR_CHECK(!salvage || !database_path.empty(), "--salvage needs --database FILE (it salvages FILE.journal)");
  VPR_CHECK(latency_window >= 1, "--latency-window must be >= 1, got ", latency_window);
  shard.Check();
  dds.Check();
  metrics.Check();
}

}  // namespace vpr::matcher
