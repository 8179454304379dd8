// The extractor's counters as an ExtractorStatus (the message `vpr status` prints), built from
// counters set here by hand.
#include "extractor/extractor_status_wire.h"

#include <gtest/gtest.h>

namespace vpr::extractor {
namespace {

TEST(ExtractorStatusWire, OneInputStatusPerInputWithItsCounters) {
  SourceStats stats({"front (dds camera, query)", "night (folder, reference)"});
  stats.at(0).received = 40;
  stats.at(0).encoded = 37;
  stats.at(0).published = 36;
  stats.at(0).dropped = 2;
  stats.at(0).failed = 1;
  stats.at(0).lost = 3;
  stats.at(1).received = 200;
  stats.at(1).encoded = 200;
  stats.at(1).published = 200;
  std::vector<FrameInfo> inputs(2);
  inputs[0].source = "front";
  inputs[0].role = Role::kQuery;
  inputs[1].source = "night";
  inputs[1].role = Role::kReference;
  const vpr_msgs::msg::ExtractorStatus s =
      ExtractorStatusMessage("vpr-extractor-host-1-ab", 98765, inputs, stats, {4.5f}, {"step 1439 < width 480 x 3"},
                             {35, 197}, {1, 3});
  EXPECT_EQ(s.wire_version(), 1u);
  EXPECT_EQ(s.client_id(), "vpr-extractor-host-1-ab");
  EXPECT_EQ(s.uptime_ms(), 98765u);
  ASSERT_EQ(s.inputs().size(), 2u);
  const vpr_msgs::msg::InputStatus& a = s.inputs()[0];
  EXPECT_EQ(a.source(), "front");
  EXPECT_EQ(a.role(), "query");
  EXPECT_EQ(a.received(), 40u);
  EXPECT_EQ(a.encoded(), 37u);
  EXPECT_EQ(a.published(), 36u);
  EXPECT_EQ(a.dropped(), 2u);
  EXPECT_EQ(a.lost(), 3u);
  EXPECT_EQ(a.failed(), 1u);
  EXPECT_EQ(a.confirmed(), 35u);
  EXPECT_EQ(a.rejected(), 1u);
  EXPECT_EQ(a.rate_hz(), 4.5f);
  EXPECT_EQ(a.last_error(), "step 1439 < width 480 x 3");
  const vpr_msgs::msg::InputStatus& b = s.inputs()[1];
  EXPECT_EQ(b.source(), "night");
  EXPECT_EQ(b.role(), "reference");
  EXPECT_EQ(b.received(), 200u);
  EXPECT_EQ(b.confirmed(), 197u);
  EXPECT_EQ(b.rejected(), 3u);
  EXPECT_EQ(b.rate_hz(), 0.f) << "no rate given";
  EXPECT_EQ(b.last_error(), "");
}

}  // namespace
}  // namespace vpr::extractor
