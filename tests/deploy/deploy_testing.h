// What the deployment-profile tests share: the shipped profile files, a free UDP port on 127.0.0.1,
// and a copy of deploy/dds/discovery_server.xml whose server port is that port (the shipped file
// names 11811, which a test cannot count on being free).
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "util/check.h"

namespace vpr::deploy_testing {

inline std::string ProfilesFile(const std::string& name) { return std::string(VPR_DEPLOY_DDS_DIR) + "/" + name; }

// A UDP port the kernel just handed out on 127.0.0.1 (closed again: a small race, fine for tests).
inline int FreeUdpPort() {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  VPR_CHECK(fd >= 0, "socket() failed");
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof a;
  const bool ok = ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
                  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) == 0;
  ::close(fd);
  VPR_CHECK(ok, "cannot bind a UDP socket on 127.0.0.1");
  return ntohs(a.sin_port);
}

// deploy/dds/discovery_server.xml with every "<port>11811</port>" replaced by `port`, written once per
// process (Fast DDS keeps loaded profiles for the process's lifetime, so one copy is loaded once).
struct DiscoveryServerProfiles {
  int port = 0;
  std::string path;

  static const DiscoveryServerProfiles& Get() {
    static const DiscoveryServerProfiles* p = [] {
      auto* d = new DiscoveryServerProfiles;
      d->port = FreeUdpPort();
      std::ifstream in(ProfilesFile("discovery_server.xml"));
      std::stringstream text;
      text << in.rdbuf();
      std::string xml = text.str();
      const std::string from = "<port>11811</port>", to = "<port>" + std::to_string(d->port) + "</port>";
      size_t replaced = 0;
      for (size_t at = xml.find(from); at != std::string::npos; at = xml.find(from, at + to.size()), ++replaced)
        xml.replace(at, from.size(), to);
      VPR_CHECK(replaced == 2, "discovery_server.xml should name port 11811 twice (server, client), found ", replaced);
      d->path = (std::filesystem::temp_directory_path() /
                 ("vpr_discovery_server_" + std::to_string(::getpid()) + ".xml")).string();
      std::ofstream(d->path) << xml;
      std::atexit([] { std::filesystem::remove(Get().path); });
      return d;
    }();
    return *p;
  }
};

// fast-discovery-server -i 0 (server id 0) has this GUID prefix; ds_client names it.
inline const char* kServerZeroPrefix = "44.53.00.5f.45.50.52.4f.53.49.4d.41";

}  // namespace vpr::deploy_testing
