// What an outsider on the wire sees: every packet on the loopback interface, read by a raw packet
// socket (AF_PACKET) on a thread, kept for a search of plaintext. Needs CAP_NET_RAW: the wire test runs
// in a network namespace of its own (unshare -rn, tests/security/in_network_namespace.sh), where the
// user has it and the only traffic is the test's own.
#pragma once

#include <arpa/inet.h>
#include <linux/if_ether.h>
#include <linux/if_packet.h>
#include <net/if.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace vpr::security_testing {

class PacketCapture {
 public:
  static constexpr size_t kMaxBytes = size_t{256} << 20;  // beyond, packets are counted, not kept

  // Opens the socket; ok() false (error() says why) when the process may not capture.
  PacketCapture() {
    fd_ = ::socket(AF_PACKET, SOCK_RAW | SOCK_CLOEXEC, htons(ETH_P_ALL));
    if (fd_ < 0) {
      error_ = std::string("socket(AF_PACKET): ") + std::strerror(errno);
      return;
    }
    sockaddr_ll where{};
    where.sll_family = AF_PACKET;
    where.sll_protocol = htons(ETH_P_ALL);
    where.sll_ifindex = static_cast<int>(::if_nametoindex("lo"));
    if (where.sll_ifindex == 0 || ::bind(fd_, reinterpret_cast<sockaddr*>(&where), sizeof where) != 0) {
      error_ = std::string("bind to lo: ") + std::strerror(errno);
      ::close(fd_);
      fd_ = -1;
      return;
    }
    // A large receive buffer, and the kernel's count of packets dropped for want of room (drops()):
    // "not in the capture" means something only when nothing was dropped.
    const int size = 16 << 20;
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &size, sizeof size);
    Statistics();  // resets the kernel's counters
    thread_ = std::thread([this] { Read(); });
  }
  ~PacketCapture() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
    if (fd_ >= 0) ::close(fd_);
  }
  PacketCapture(const PacketCapture&) = delete;
  PacketCapture& operator=(const PacketCapture&) = delete;

  bool ok() const { return fd_ >= 0; }
  const std::string& error() const { return error_; }

  // Drops what was captured so far (a new window starts).
  void Clear() {
    std::lock_guard<std::mutex> lock(mutex_);
    bytes_.clear();
    kept_ = 0;
    packets_ = 0;
    drops_ = 0;
    not_kept_ = 0;
    Statistics();
  }
  // Packets the kernel dropped since the last Clear (its buffer full), plus those not kept (kMaxBytes).
  size_t drops() {
    const size_t kernel = Statistics();
    std::lock_guard<std::mutex> lock(mutex_);
    drops_ += kernel;
    return drops_ + not_kept_;
  }
  // Whether `needle` occurs in any packet captured since the last Clear (packets are searched one by
  // one, so a match never spans two).
  bool Contains(const std::string& needle) const {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const std::string& p : bytes_)
      if (std::search(p.begin(), p.end(), needle.begin(), needle.end()) != p.end()) return true;
    return false;
  }
  size_t packets() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return packets_;
  }
  size_t bytes() const {
    std::lock_guard<std::mutex> lock(mutex_);
    size_t n = 0;
    for (const std::string& p : bytes_) n += p.size();
    return n;
  }

 private:
  void Read() {
    std::vector<char> buffer(1 << 17);
    while (!stop_) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 50) <= 0) continue;
      const ssize_t n = ::recv(fd_, buffer.data(), buffer.size(), 0);
      if (n <= 0) continue;
      std::lock_guard<std::mutex> lock(mutex_);
      ++packets_;
      if (kept_ + static_cast<size_t>(n) <= kMaxBytes) {
        bytes_.emplace_back(buffer.data(), static_cast<size_t>(n));
        kept_ += static_cast<size_t>(n);
      } else {
        ++not_kept_;
      }
    }
  }

  // The kernel's drop count since the previous call (reading resets it).
  size_t Statistics() {
    tpacket_stats stats{};
    socklen_t length = sizeof stats;
    if (fd_ < 0 || ::getsockopt(fd_, SOL_PACKET, PACKET_STATISTICS, &stats, &length) != 0) return 0;
    return stats.tp_drops;
  }

  int fd_ = -1;
  std::string error_;
  std::atomic<bool> stop_{false};
  mutable std::mutex mutex_;
  std::vector<std::string> bytes_;
  size_t kept_ = 0;
  size_t packets_ = 0;
  size_t drops_ = 0;     // by the kernel, since Clear
  size_t not_kept_ = 0;  // beyond kMaxBytes, since Clear
  std::thread thread_;
};

}  // namespace vpr::security_testing
