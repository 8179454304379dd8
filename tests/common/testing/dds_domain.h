// The DDS domain of one test (docs/dds.md, "Tests"), shared by every test that starts participants:
// tests running at the same time (ctest -j) must never share a domain, or they see each other's
// matchers and descriptors.
#pragma once

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <cstdlib>
#include <functional>
#include <map>
#include <string>

namespace vpr::testing {

// A DDS domain id in [0, 232] of this test's own: starting from a hash of the running test's name and
// the process id, the first domain whose lock file /tmp/vpr_dds_domain_N.lock this process can flock
// exclusively and has not claimed before; the lock lasts until the process exits (or crashes). Each
// call claims another domain (a test wanting two gets two). $VPR_TEST_DOMAIN overrides it (to
// reproduce a run, or to make two tests share a domain on purpose).
inline int ClaimTestDomain() {
  if (const char* forced = std::getenv("VPR_TEST_DOMAIN")) return std::atoi(forced);
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "none";
  name += "/" + std::to_string(::getpid());
  static std::map<int, int> held;  // domain -> open, locked file descriptor (never closed)
  const int start = static_cast<int>(std::hash<std::string>{}(name) % 233);
  for (int i = 0; i < 233; ++i) {
    const int domain = (start + i) % 233;
    if (held.count(domain)) continue;
    const std::string path = "/tmp/vpr_dds_domain_" + std::to_string(domain) + ".lock";
    const int fd = ::open(path.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0666);
    if (fd < 0) continue;
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) {
      held[domain] = fd;
      return domain;
    }
    ::close(fd);
  }
  ADD_FAILURE() << "every DDS domain 0..232 is locked by another test process";
  return start;
}

}  // namespace vpr::testing
