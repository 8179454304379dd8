#include "util/service_notify.h"

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstddef>
#include <cstdlib>
#include <cstring>

namespace vpr {

ServiceNotifier::ServiceNotifier() {
  const char* socket = std::getenv("NOTIFY_SOCKET");
  if (socket && (socket[0] == '/' || socket[0] == '@') && std::strlen(socket) < sizeof(sockaddr_un::sun_path))
    socket_path_ = socket;
  const char* usec = std::getenv("WATCHDOG_USEC");
  const char* pid = std::getenv("WATCHDOG_PID");
  const bool ours = !pid || std::strtoll(pid, nullptr, 10) == static_cast<long long>(::getpid());
  if (usec && ours) {
    const long long period = std::strtoll(usec, nullptr, 10);
    if (period > 0) watchdog_period_ = std::chrono::microseconds(period);
  }
}

bool ServiceNotifier::Notify(const std::string& state) const {
  if (socket_path_.empty()) return false;
  const int fd = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return false;
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  std::memcpy(address.sun_path, socket_path_.data(), socket_path_.size());
  if (socket_path_[0] == '@') address.sun_path[0] = '\0';  // abstract socket: a leading NUL, no terminator
  const socklen_t length = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + socket_path_.size());
  const ssize_t sent = ::sendto(fd, state.data(), state.size(), MSG_NOSIGNAL, reinterpret_cast<sockaddr*>(&address), length);
  ::close(fd);
  return sent == static_cast<ssize_t>(state.size());
}

bool ServiceNotifier::WatchdogTick() {
  if (watchdog_period_.count() == 0 || !enabled()) return false;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_watchdog_ < watchdog_period_ / 2) return false;
  last_watchdog_ = now;
  return Notify("WATCHDOG=1");
}

}  // namespace vpr
