// vpr-matcher --metrics-port: the real executable, scraped over HTTP after a known sequence of
// requests; every value asserted is the count of what the test itself sent.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <map>
#include <random>
#include <set>
#include <sstream>

#include "matcher_fixture.h"

namespace vpr::matcher_testing {
namespace {

// A TCP port nothing listens on now (bound to port 0, then released).
int FreePort() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof(a);
  EXPECT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a)), 0);
  EXPECT_EQ(::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len), 0);
  ::close(fd);
  return ntohs(a.sin_port);
}

// GET http://127.0.0.1:PORT/metrics; "" when nothing answers.
std::string Scrape(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  timeval timeout{5, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof(timeout));
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  std::string response;
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a)) == 0) {
    const std::string request = "GET /metrics HTTP/1.0\r\nHost: 127.0.0.1\r\n\r\n";
    if (::send(fd, request.data(), request.size(), 0) == static_cast<ssize_t>(request.size())) {
      char buffer[4096];
      for (ssize_t n; (n = ::recv(fd, buffer, sizeof(buffer), 0)) > 0;) response.append(buffer, static_cast<size_t>(n));
    }
  }
  ::close(fd);
  return response;
}

// Sample lines of the text format, keyed "name{label=value,...}" with the labels sorted.
std::map<std::string, double> ParseSamples(const std::string& text) {
  std::map<std::string, double> samples;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#' || line.rfind("vpr_", 0) != 0) continue;
    const size_t brace = line.find('{');
    const size_t space = line.rfind(' ');
    std::string name = line.substr(0, std::min(brace, space));
    std::set<std::string> labels;
    if (brace != std::string::npos) {
      std::string body = line.substr(brace + 1, line.find('}') - brace - 1);
      std::istringstream parts(body);
      for (std::string part; std::getline(parts, part, ',');) {
        part.erase(std::remove(part.begin(), part.end(), '"'), part.end());
        labels.insert(part);
      }
    }
    std::string key = name + "{";
    for (const auto& l : labels) key += (key.back() == '{' ? "" : ",") + l;
    samples[key + "}"] = std::stod(line.substr(space + 1));
  }
  return samples;
}

class MatcherMetricsTest : public MatcherFixture {};

TEST_F(MatcherMetricsTest, CountsWhatItWasSent) {
  const int port = FreePort();
  StartMatcher({"--metrics-port", std::to_string(port)});
  auto client = Connect();
  std::mt19937 rng(3);
  const VladDescriptor a = RandomDescriptor(vocabulary_.V, vocabulary_.K, 5, rng);
  const VladDescriptor b = RandomDescriptor(vocabulary_.V, vocabulary_.K, 5, rng);
  client->Enrol(a, "cam", 0, 0, "", kTimeout);
  client->Enrol(b, "cam", 1, 0, "", kTimeout);
  EXPECT_EQ(client->Query(a, {}, kTimeout).matches.at(0).score, Score(a, a));
  // Two refusals of known reasons: another vocabulary, an unknown command.
  client::MatcherClient other(ClientOptions("deadbeef"));
  ASSERT_TRUE(other.WaitForMatcher(kTimeout));
  EXPECT_THROW(other.Enrol(a, "cam", 2, 0, "", kTimeout), Error);
  EXPECT_THROW(client->Command("no_such_command", kTimeout), Error);

  const std::string response = Scrape(port);
  ASSERT_NE(response.find("200 OK"), std::string::npos) << response << "\nmatcher log:\n" << MatcherLog();
  const std::map<std::string, double> s = ParseSamples(response);
  const std::string m = "matcher=" + matcher_id_;
  auto at = [&](const std::string& key) {
    const auto it = s.find(key);
    EXPECT_NE(it, s.end()) << key << " not in\n" << response;
    return it == s.end() ? -1.0 : it->second;
  };
  EXPECT_EQ(at("vpr_matcher_answers_total{" + m + ",outcome=enrolled}"), 2);
  EXPECT_EQ(at("vpr_matcher_answers_total{" + m + ",outcome=matches}"), 1);
  EXPECT_EQ(at("vpr_matcher_answers_total{" + m + ",outcome=error}"), 2);
  EXPECT_EQ(at("vpr_matcher_rejections_total{" + m + ",reason=vocabulary}"), 1);
  EXPECT_EQ(at("vpr_matcher_rejections_total{" + m + ",reason=command}"), 1);
  EXPECT_EQ(at("vpr_matcher_database_references{" + m + "}"), 2);
  EXPECT_EQ(at("vpr_matcher_answer_latency_seconds_count{" + m + ",outcome=enrolled}"), 2);
  EXPECT_EQ(at("vpr_matcher_answer_latency_seconds_bucket{le=+Inf," + m + ",outcome=enrolled}"), 2);
  // Every answer took under 10 s (the largest finite bucket), and some time at all.
  EXPECT_EQ(at("vpr_matcher_answer_latency_seconds_bucket{le=10," + m + ",outcome=matches}"), 1);
  EXPECT_GT(at("vpr_matcher_answer_latency_seconds_sum{" + m + ",outcome=matches}"), 0);
  EXPECT_EQ(matcher_->Terminate(), 0) << MatcherLog();
}

TEST_F(MatcherMetricsTest, OffByDefaultAndBadPortNamed) {
  StartMatcher();
  auto client = Connect();
  EXPECT_EQ(MatcherLog().find("metrics on"), std::string::npos) << MatcherLog();
  EXPECT_EQ(matcher_->Terminate(), 0);
  StartMatcher({"--metrics-port", "70000"}, "bad_port.log");
  const std::optional<int> code = matcher_->WaitExit(kTimeout);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 2);  // refused while parsing (matcher_flags.cc)
  EXPECT_NE(MatcherLog().find("--metrics-port: 70000 is outside 0..65535"), std::string::npos) << MatcherLog();
}

}  // namespace
}  // namespace vpr::matcher_testing
