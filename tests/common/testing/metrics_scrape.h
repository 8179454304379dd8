// Scraping a service's Prometheus endpoint in tests (vpr-matcher / vpr-extractor --metrics-port):
// a free port, one GET of /metrics, and the text format parsed into samples keyed by name and
// sorted labels, so a test asserts values it knows from elsewhere.
#pragma once

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>

namespace vpr::testing {

// A TCP port nothing listens on now (bound to port 0, then released).
inline int FreePort() {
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
inline std::string Scrape(int port) {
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
inline std::map<std::string, double> ParseSamples(const std::string& text) {
  std::map<std::string, double> samples;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#' || line.rfind("vpr_", 0) != 0) continue;
    const size_t brace = line.find('{');
    const size_t space = line.rfind(' ');
    std::string name = line.substr(0, std::min(brace, space));
    std::set<std::string> labels;
    if (brace != std::string::npos) {
      std::string body = line.substr(brace + 1, line.rfind('}') - brace - 1);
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

// One scrape, parsed; `at(key)` fails the test (and returns -1) for a sample that is not there.
class Scraped {
 public:
  explicit Scraped(int port) : text_(Scrape(port)), samples_(ParseSamples(text_)) {}
  bool ok() const { return text_.find("200 OK") != std::string::npos; }
  const std::string& text() const { return text_; }
  bool has(const std::string& key) const { return samples_.count(key) > 0; }
  double at(const std::string& key) const {
    const auto it = samples_.find(key);
    EXPECT_NE(it, samples_.end()) << key << " not in\n" << text_;
    return it == samples_.end() ? -1.0 : it->second;
  }
  // The sum of every sample of `name` whose labels include all of `labels` ("a=b" each).
  double Sum(const std::string& name, const std::set<std::string>& labels = {}) const {
    double sum = 0;
    for (const auto& [key, value] : samples_) {
      if (key.compare(0, name.size() + 1, name + "{") != 0) continue;
      const std::string body = "," + key.substr(name.size() + 1, key.size() - name.size() - 2) + ",";
      bool all = true;
      for (const std::string& l : labels) all &= body.find("," + l + ",") != std::string::npos;
      if (all) sum += value;
    }
    return sum;
  }

 private:
  std::string text_;
  std::map<std::string, double> samples_;
};

// Scrapes until `ready` holds of a scrape, or `timeout` passes; returns the last scrape. A service
// counts an answer just after writing it, so a client that has its answer may scrape a moment too
// early: wait for a total the test knows, then assert how it splits.
inline Scraped ScrapeWhen(int port, const std::function<bool(const Scraped&)>& ready,
                          std::chrono::milliseconds timeout = std::chrono::milliseconds(10000)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    Scraped s(port);
    if (ready(s) || std::chrono::steady_clock::now() >= deadline) return s;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

}  // namespace vpr::testing
