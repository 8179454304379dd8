#include "extractor/extractor_status_wire.h"

#include <algorithm>

#include "dds/wire_bounds.h"
#include "dds/wire_version.h"

namespace vpr::extractor {

vpr_msgs::msg::ExtractorStatus ExtractorStatusMessage(const std::string& client_id, uint64_t uptime_ms,
                                                      const std::vector<FrameInfo>& inputs, const SourceStats& stats,
                                                      const std::vector<float>& rates_hz,
                                                      const std::vector<std::string>& last_errors,
                                                      const std::vector<uint64_t>& confirmed,
                                                      const std::vector<uint64_t>& rejected) {
  vpr_msgs::msg::ExtractorStatus m;
  m.wire_version(dds::kWireVersion);
  m.client_id(client_id);
  m.uptime_ms(uptime_ms);
  const size_t n = std::min<size_t>({inputs.size(), static_cast<size_t>(stats.size()), dds::kMaxInputs});
  for (size_t i = 0; i < n; ++i) {
    const CountersSnapshot c = stats.Snapshot(static_cast<int>(i));
    vpr_msgs::msg::InputStatus in;
    in.source(inputs[i].source);
    in.role(ToString(inputs[i].role));
    in.received(c.received);
    in.encoded(c.encoded);
    in.published(c.published);
    in.confirmed(i < confirmed.size() ? confirmed[i] : 0);
    in.dropped(c.dropped);
    in.lost(c.lost);
    in.failed(c.failed);
    in.rejected(i < rejected.size() ? rejected[i] : 0);
    in.rate_hz(i < rates_hz.size() ? rates_hz[i] : 0.f);
    in.last_error(i < last_errors.size() ? last_errors[i].substr(0, dds::kMaxLastErrorBytes) : std::string());
    m.inputs().push_back(std::move(in));
  }
  return m;
}

}  // namespace vpr::extractor
