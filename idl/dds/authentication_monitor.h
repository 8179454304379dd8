// Which remote participants a secured participant authenticated and which it refused, for status
// counters and log lines (docs/security.md, "Refused participants"). Fast DDS reports a failed
// authentication only on the side that verifies the other's certificate first (the GUID order
// decides; the other side's handshake just stays pending), so a participant that is discovered and
// not authenticated within the grace period counts as refused too: every intruder with another CA's
// certificate is seen, whichever side it is. Participants without DDS-Security are refused at once.
//
// Installed by vpr::dds::Participant as its listener with no DDS status enabled, so readers' and
// writers' own listeners still get every event. Thread-safe.
#pragma once

#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

namespace vpr::dds {

struct RefusedParticipant {
  std::string guid_prefix;  // hex, "01.0f.ab...."
  std::string reason;       // why it counts as refused
};

class AuthenticationMonitor : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  using Clock = std::chrono::steady_clock;
  // Called once per refused participant, on a Fast DDS thread or the monitor's; must not block.
  using RefusedCallback = std::function<void(const RefusedParticipant&)>;
  static constexpr std::chrono::milliseconds kDefaultGrace{10000};  // the loopback profile's lease
  static constexpr size_t kMaxTracked = 10000;  // remote participants remembered per state

  // `owner` names the local participant in the default log line.
  explicit AuthenticationMonitor(std::string owner);
  ~AuthenticationMonitor() override;
  AuthenticationMonitor(const AuthenticationMonitor&) = delete;
  AuthenticationMonitor& operator=(const AuthenticationMonitor&) = delete;

  // Starts the thread that counts discovered participants that stay unauthenticated (secured only).
  void Start();
  // Stops that thread and calls no callback any more (before the participant is deleted).
  void Stop();
  void set_grace(std::chrono::milliseconds grace);

  // Distinct remote participants refused / authenticated so far (a refused one that authenticates
  // later is moved to authenticated).
  uint64_t refused() const;
  uint64_t authenticated() const;
  // Replaces the callback; an empty one restores the default (one line on stderr).
  void SetRefusedCallback(RefusedCallback callback);

  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;
  void onParticipantAuthentication(eprosima::fastdds::dds::DomainParticipant* participant,
                                   eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override;

 private:
  // Marks `prefix` refused (once) and returns whether it is new; call with mutex_ held.
  bool MarkRefused(const std::string& prefix);
  // Refuses the participants pending for longer than the grace period; returns them.
  std::vector<RefusedParticipant> Sweep();
  void Report(const std::vector<RefusedParticipant>& refused);
  void SweepLoop();

  const std::string owner_;
  mutable std::mutex mutex_;  // guards the state below (not callback_)
  std::chrono::milliseconds grace_ = kDefaultGrace;
  std::map<std::string, Clock::time_point> pending_;  // discovered, not yet authenticated
  std::set<std::string> refused_, authenticated_;
  uint64_t refused_untracked_ = 0;  // refused beyond kMaxTracked
  RefusedCallback callback_;  // guarded by report_mutex_
  bool tracking_ = false;  // Start() called: unsecured participants track nothing
  bool stop_ = false;
  std::condition_variable wake_;
  std::thread sweeper_;
  std::mutex report_mutex_;  // one callback at a time, outside mutex_; guards callback_, stopped_
  bool stopped_ = false;
};

}  // namespace vpr::dds
