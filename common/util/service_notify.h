// systemd's service notification protocol (sd_notify(3)) for Type=notify units: READY=1 once the
// service works, WATCHDOG=1 at least every WatchdogSec/2 while it keeps working, STOPPING=1 on the way
// out. Speaks the protocol itself (one datagram to the AF_UNIX socket $NOTIFY_SOCKET names; systemd
// documents it as stable and meant to be reimplemented) instead of linking libsystemd, so that the
// library, and every program linking vpr::core, gains no dependency for a dozen lines of code.
// Outside systemd (no $NOTIFY_SOCKET) every call does nothing.
#pragma once

#include <chrono>
#include <string>

namespace vpr {

class ServiceNotifier {
 public:
  // Reads $NOTIFY_SOCKET, $WATCHDOG_USEC and $WATCHDOG_PID (the watchdog is this process's only when
  // WATCHDOG_PID is unset or names it).
  ServiceNotifier();

  bool enabled() const { return !socket_path_.empty(); }
  // WatchdogSec of the unit; zero when there is no watchdog.
  std::chrono::microseconds watchdog_period() const { return watchdog_period_; }

  // Sends `state` (newline-separated "KEY=VALUE" lines); false when disabled or the send failed.
  bool Notify(const std::string& state) const;
  bool Ready() const { return Notify("READY=1"); }
  bool Stopping() const { return Notify("STOPPING=1"); }
  // WATCHDOG=1 when half the period has passed since the last one: call it from the loop whose
  // progress shows the service alive, at least every period/2. True when one was sent.
  bool WatchdogTick();

 private:
  std::string socket_path_;  // "@name" = abstract namespace
  std::chrono::microseconds watchdog_period_{0};
  std::chrono::steady_clock::time_point last_watchdog_{};
};

}  // namespace vpr
