#include "dds/decode_guard.h"

namespace vpr::dds {

namespace {
thread_local std::string g_last_write_refusal;
}  // namespace

const std::string& LastWriteRefusal() { return g_last_write_refusal; }
void SetLastWriteRefusal(std::string reason) { g_last_write_refusal = std::move(reason); }

void MarkUndecodable(vpr_msgs::msg::Descriptor& m, const std::string& reason) {
  m.wire_version(kUndecodableWireVersion);
  m.kind(kUndecodableKind);
  m.metadata(reason);
}

void MarkUndecodable(vpr_msgs::msg::Command& m, const std::string& reason) {
  m.wire_version(kUndecodableWireVersion);
  m.command("");
  m.argument(reason);
}

void MarkUndecodable(vpr_msgs::msg::Answer& m, const std::string& reason) {
  m.wire_version(kUndecodableWireVersion);
  m.kind(kUndecodableKind);
  m.error(reason);
}

void MarkUndecodable(vpr_msgs::msg::MatcherStatus& m, const std::string&) { m.wire_version(kUndecodableWireVersion); }
void MarkUndecodable(vpr_msgs::msg::ExtractorStatus& m, const std::string&) {
  m.wire_version(kUndecodableWireVersion);
}

void MarkUndecodable(sensor_msgs::msg::Image& m, const std::string& reason) {
  m.width(0);
  m.height(0);
  m.data().clear();
  m.encoding(kUndecodableImagePrefix + reason);
}

void MarkUndecodable(sensor_msgs::msg::CompressedImage& m, const std::string& reason) {
  m.data().clear();
  m.format(kUndecodableImagePrefix + reason);
}

}  // namespace vpr::dds
