#include "bench_domain.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <string>

#include "util/check.h"

namespace vpr::bench {

int ClaimDomain() {
  const int start = static_cast<int>(::getpid() % 233);
  for (int i = 0; i < 233; ++i) {
    const int domain = (start + i) % 233;
    const std::string path = "/tmp/vpr_dds_domain_" + std::to_string(domain) + ".lock";
    const int fd = ::open(path.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0666);
    if (fd < 0) continue;
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) return domain;  // fd stays open: the lock lives with us
    ::close(fd);
  }
  Fail("every DDS domain 0..232 is locked by another process; pass --domain");
}

}  // namespace vpr::bench
