#include "client_id.h"

#include <unistd.h>

#include <cstdio>
#include <random>

namespace vpr::client {

std::string MakeClientId() {
  char host[256] = {};
  if (gethostname(host, sizeof host - 1) != 0 || host[0] == '\0') std::snprintf(host, sizeof host, "host");
  std::random_device rd;
  std::mt19937 gen(rd());
  char out[320];
  std::snprintf(out, sizeof out, "%s-%ld-%08x", host, static_cast<long>(getpid()), static_cast<unsigned>(gen()));
  return out;
}

}  // namespace vpr::client
