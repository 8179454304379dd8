#include "dds/authentication_monitor.h"

#include <iostream>
#include <sstream>

namespace vpr::dds {

using eprosima::fastrtps::rtps::ParticipantAuthenticationInfo;
using eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;

namespace {
std::string PrefixOf(const eprosima::fastrtps::rtps::GUID_t& guid) {
  std::ostringstream s;
  s << guid.guidPrefix;
  return s.str();
}
}  // namespace

AuthenticationMonitor::AuthenticationMonitor(std::string owner) : owner_(std::move(owner)) {}

AuthenticationMonitor::~AuthenticationMonitor() { Stop(); }

void AuthenticationMonitor::Stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (sweeper_.joinable()) sweeper_.join();
  std::lock_guard<std::mutex> lock(report_mutex_);
  stopped_ = true;
}

void AuthenticationMonitor::Start() {
  std::lock_guard<std::mutex> lock(mutex_);
  tracking_ = true;
  if (!sweeper_.joinable()) sweeper_ = std::thread([this] { SweepLoop(); });
}

void AuthenticationMonitor::set_grace(std::chrono::milliseconds grace) {
  std::lock_guard<std::mutex> lock(mutex_);
  grace_ = grace;
}

uint64_t AuthenticationMonitor::refused() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return refused_.size() + refused_untracked_;
}

uint64_t AuthenticationMonitor::authenticated() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return authenticated_.size();
}

void AuthenticationMonitor::SetRefusedCallback(RefusedCallback callback) {
  std::lock_guard<std::mutex> lock(report_mutex_);
  callback_ = std::move(callback);
}

bool AuthenticationMonitor::MarkRefused(const std::string& prefix) {
  pending_.erase(prefix);
  if (refused_.count(prefix)) return false;
  if (refused_.size() < kMaxTracked) refused_.insert(prefix);
  else ++refused_untracked_;
  return true;
}

void AuthenticationMonitor::on_participant_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                                     ParticipantDiscoveryInfo&& info) {
  try {  // nothing may throw into Fast DDS
    const std::string prefix = PrefixOf(info.info.m_guid);
    std::lock_guard<std::mutex> lock(mutex_);
    if (!tracking_) return;
    if (info.status == ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT) {
      if (!authenticated_.count(prefix) && !refused_.count(prefix) && pending_.size() < kMaxTracked)
        pending_.emplace(prefix, Clock::now());
    } else if (info.status == ParticipantDiscoveryInfo::REMOVED_PARTICIPANT ||
               info.status == ParticipantDiscoveryInfo::DROPPED_PARTICIPANT) {
      pending_.erase(prefix);  // gone before its grace period ended: not counted
    }
  } catch (...) {
  }
}

void AuthenticationMonitor::onParticipantAuthentication(eprosima::fastdds::dds::DomainParticipant*,
                                                        ParticipantAuthenticationInfo&& info) {
  try {
    const std::string prefix = PrefixOf(info.guid);
    std::vector<RefusedParticipant> report;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (info.status == ParticipantAuthenticationInfo::AUTHORIZED_PARTICIPANT) {
        pending_.erase(prefix);
        refused_.erase(prefix);  // it was only late
        if (authenticated_.size() < kMaxTracked) authenticated_.insert(prefix);
        return;
      }
      if (MarkRefused(prefix))
        report.push_back({prefix,
                          "its DDS-Security authentication failed (no security, another identity CA, or a revoked "
                          "or expired certificate)"});
    }
    Report(report);
  } catch (...) {
  }
}

std::vector<RefusedParticipant> AuthenticationMonitor::Sweep() {
  std::vector<RefusedParticipant> out;
  std::lock_guard<std::mutex> lock(mutex_);
  const auto now = Clock::now();
  for (auto it = pending_.begin(); it != pending_.end();) {
    const std::string prefix = it->first;
    if (now - it->second < grace_) {
      ++it;
      continue;
    }
    ++it;  // MarkRefused erases the entry
    if (MarkRefused(prefix))
      out.push_back({prefix, "discovered but not authenticated within " + std::to_string(grace_.count()) +
                                 " ms (its handshake failed on its side: another identity CA?)"});
  }
  return out;
}

void AuthenticationMonitor::Report(const std::vector<RefusedParticipant>& refused) {
  if (refused.empty()) return;
  std::lock_guard<std::mutex> lock(report_mutex_);
  if (stopped_) return;
  for (const RefusedParticipant& r : refused) {
    if (callback_) {
      callback_(r);
    } else {
      std::cerr << "vpr dds: participant '" << owner_ << "' refused remote participant " << r.guid_prefix << ": "
                << r.reason << std::endl;
    }
  }
}

void AuthenticationMonitor::SweepLoop() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stop_) {
    wake_.wait_for(lock, std::chrono::milliseconds(250));
    if (stop_) break;
    lock.unlock();
    try {
      Report(Sweep());
    } catch (...) {
    }
    lock.lock();
  }
}

}  // namespace vpr::dds
