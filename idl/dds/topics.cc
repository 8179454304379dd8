#include "dds/topics.h"

#include "util/check.h"

namespace vpr::dds {

namespace {

constexpr size_t kMaxNamespaceBytes = 200;  // rt/ + NS + /vpr/extractor_status stays under DDS's 256

// `ns` without one leading and one trailing slash.
std::string Stripped(const std::string& ns) {
  size_t begin = 0, end = ns.size();
  if (begin < end && ns[begin] == '/') ++begin;
  if (end > begin && ns[end - 1] == '/') --end;
  return ns.substr(begin, end - begin);
}

bool IsAlpha(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
bool IsDigit(char c) { return c >= '0' && c <= '9'; }

}  // namespace

void CheckNamespace(const std::string& ns) {
  VPR_CHECK(ns.find("//") == std::string::npos, "namespace '", ns, "' has an empty name token ('//')");
  const std::string s = Stripped(ns);
  VPR_CHECK(s.size() <= kMaxNamespaceBytes, "namespace '", ns, "' is ", s.size(), " bytes long (at most ",
            kMaxNamespaceBytes, ")");
  bool token_start = true;
  for (size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (c == '/') {
      VPR_CHECK(!token_start, "namespace '", ns, "' has an empty name token (two '/' in a row, or a lone '/')");
      token_start = true;
      continue;
    }
    VPR_CHECK(IsAlpha(c) || IsDigit(c), "namespace '", ns, "' has the character '", c,
              "' (ROS 2 names are letters, digits and '_' separated by '/')");
    VPR_CHECK(!(token_start && IsDigit(c)), "namespace '", ns, "': a name token must not start with a digit ('", c,
              "' at position ", i, ")");
    token_start = false;
  }
  VPR_CHECK(s.empty() || !token_start, "namespace '", ns, "' ends with an empty name token");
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
