#include "dds/topics.h"

#include "util/check.h"

namespace vpr::dds {

namespace {

constexpr size_t kMaxNamespaceBytes = 200;  // rt/ + NS + /vpr/extractor_status stays under DDS's 256
constexpr size_t kMaxTopicBytes = 230;      // rt/ + topic + /image_raw/compressed stays under 256

// `ns` without one leading and one trailing slash.
std::string Stripped(const std::string& ns) {
  size_t begin = 0, end = ns.size();
  if (begin < end && ns[begin] == '/') ++begin;
  if (end > begin && ns[end - 1] == '/') --end;
  return ns.substr(begin, end - begin);
}

bool IsAlpha(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
bool IsDigit(char c) { return c >= '0' && c <= '9'; }

// ROS 2's name rules for `name` (a namespace, or a topic when `topic`): one leading slash (and, for
// a namespace, one trailing slash) dropped, the rest tokens of letters, digits and '_' separated by
// single '/', none starting with a digit, at most `max_bytes`. Messages call it "<what> '<name>'".
void CheckRosName(const char* what, const std::string& name, bool topic, size_t max_bytes) {
  VPR_CHECK(name.find("//") == std::string::npos, what, " '", name, "' has an empty name token ('//')");
  VPR_CHECK(!topic || name.empty() || name.back() != '/', what, " '", name, "' ends with '/'");
  const std::string s = Stripped(name);
  VPR_CHECK(!topic || !s.empty(), what, " '", name, "' is empty");
  VPR_CHECK(s.size() <= max_bytes, what, " '", name, "' is ", s.size(), " bytes long (at most ", max_bytes, ")");
  bool token_start = true;
  for (size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (c == '/') {
      VPR_CHECK(!token_start, what, " '", name, "' has an empty name token (two '/' in a row, or a lone '/')");
      token_start = true;
      continue;
    }
    VPR_CHECK(IsAlpha(c) || IsDigit(c), what, " '", name, "' has the character '", c,
              "' (ROS 2 names are letters, digits and '_' separated by '/')");
    VPR_CHECK(!(token_start && IsDigit(c)), what, " '", name, "': a name token must not start with a digit ('", c,
              "' at position ", i, ")");
    token_start = false;
  }
  VPR_CHECK(s.empty() || !token_start, what, " '", name, "' ends with an empty name token");
}

}  // namespace

void CheckNamespace(const std::string& ns) { CheckRosName("namespace", ns, false, kMaxNamespaceBytes); }

std::string RosName(const std::string& topic) {
  CheckRosName("topic", topic, true, kMaxTopicBytes);
  return Stripped(topic);
}

std::string RosTopic(const std::string& topic) { return "rt/" + RosName(topic); }

namespace {
// The camera's name as a ROS 2 name ("/front" -> "front"), room left for /image_raw/compressed.
std::string CameraName(const std::string& camera) {
  CheckRosName("camera", camera, true, kMaxTopicBytes - std::string("/image_raw/compressed").size());
  return Stripped(camera);
}
}  // namespace

std::string ImageTopic(const std::string& camera) { return "rt/" + CameraName(camera) + "/image_raw"; }

std::string CompressedImageTopic(const std::string& camera) {
  return "rt/" + CameraName(camera) + "/image_raw/compressed";
}

TopicNames Topics(const std::string& ns) {
  CheckNamespace(ns);
  const std::string s = Stripped(ns);
  const std::string prefix = "rt/" + (s.empty() ? "" : s + "/") + "vpr/";
  TopicNames t;
  t.enrolments = prefix + "enrolments";
  t.queries = prefix + "queries";
  t.commands = prefix + "commands";
  t.answers = prefix + "answers";
  t.matcher_status = prefix + "matcher_status";
  t.extractor_status = prefix + "extractor_status";
  return t;
}

}  // namespace vpr::dds
