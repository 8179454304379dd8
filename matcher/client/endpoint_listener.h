// Listeners of the client's DDS endpoints. Fast DDS calls them on its own threads while holding its
// own locks, so they only record a count or a flag and wake whoever waits; nothing in them calls back
// into DDS or can throw.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/rtps/common/Guid.h>
#include <fastdds/rtps/common/InstanceHandle.h>
#include <mutex>
#include <set>

namespace vpr::client {

// One condition variable for every event of a client: matches and data. Waiters re-check their own
// predicate (atomics, or `data_pending` under the mutex).
class EventSignal {
 public:
  using Deadline = std::chrono::steady_clock::time_point;

  void Notify(bool data) noexcept {
    try {
      std::lock_guard<std::mutex> lock(mutex_);
      if (data) data_pending_ = true;
    } catch (...) {
      // Only a broken system makes lock() throw; never let it reach Fast DDS.
    }
    cv_.notify_all();
  }

  // Waits for `predicate` (called under the mutex) until the deadline; its last value.
  template <typename Predicate>
  bool WaitUntil(Deadline deadline, Predicate predicate) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_until(lock, deadline, predicate);
  }

  // Waits until data arrived or `stop` is set; returns false on stop. Clears the data flag.
  bool WaitForData(const std::atomic<bool>& stop) {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait(lock, [&] { return data_pending_ || stop.load(); });
    data_pending_ = false;
    return !stop.load();
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  bool data_pending_ = false;
};

// Counts the remote endpoints matched with one writer or reader, and signals its data. A writer's
// listener also remembers which participants its matched readers live in (MatchedIn).
class EndpointListener : public eprosima::fastdds::dds::DataWriterListener,
                         public eprosima::fastdds::dds::DataReaderListener {
 public:
  using GuidPrefix = eprosima::fastrtps::rtps::GuidPrefix_t;

  explicit EndpointListener(EventSignal& signal) : signal_(signal) {}

  void on_publication_matched(eprosima::fastdds::dds::DataWriter*,
                              const eprosima::fastdds::dds::PublicationMatchedStatus& status) override {
    try {
      const eprosima::fastrtps::rtps::GUID_t reader = eprosima::fastrtps::rtps::iHandle2GUID(status.last_subscription_handle);
      std::lock_guard<std::mutex> lock(readers_mutex_);
      if (status.current_count_change > 0) readers_.insert(reader);
      if (status.current_count_change < 0) readers_.erase(reader);
    } catch (...) {
      // Nothing may escape into Fast DDS (only a broken system makes these throw).
    }
    matched_ = status.current_count;
    signal_.Notify(false);
  }
  void on_subscription_matched(eprosima::fastdds::dds::DataReader*,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& status) override {
    matched_ = status.current_count;
    signal_.Notify(false);
  }
  void on_data_available(eprosima::fastdds::dds::DataReader*) override { signal_.Notify(true); }

  int matched() const { return matched_.load(); }

  // Whether a reader this writer is matched with belongs to participant `participant`.
  bool MatchedIn(const GuidPrefix& participant) const {
    std::lock_guard<std::mutex> lock(readers_mutex_);
    for (const auto& r : readers_)
      if (r.guidPrefix == participant) return true;
    return false;
  }

 private:
  EventSignal& signal_;
  std::atomic<int> matched_{0};
  mutable std::mutex readers_mutex_;
  std::set<eprosima::fastrtps::rtps::GUID_t> readers_;
};

}  // namespace vpr::client
