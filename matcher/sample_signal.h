// A DataReaderListener that only signals: Fast DDS calls it on its own threads, where the matcher
// must neither block nor throw, so all it does is raise a flag a worker thread waits on.
#pragma once

#include <atomic>
#include <condition_variable>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/topic/TopicDescription.hpp>
#include <mutex>

#include "util/log.h"

namespace vpr::matcher {

// Thread-safety: the callbacks, Wait and Wake may run on any threads. One signal may serve several
// readers (the waiter then drains them all).
class SampleSignal : public eprosima::fastdds::dds::DataReaderListener {
 public:
  void on_data_available(eprosima::fastdds::dds::DataReader*) override { Wake(); }

  // A client whose QoS cannot match never hears from the matcher: say so where an operator looks.
  void on_requested_incompatible_qos(eprosima::fastdds::dds::DataReader* reader,
                                     const eprosima::fastdds::dds::RequestedIncompatibleQosStatus& status) override {
    try {
      LogWarn("a writer on '", reader->get_topicdescription()->get_name(), "' has incompatible QoS (policy id ",
              static_cast<unsigned>(status.last_policy_id), "); its samples are ignored");
    } catch (...) {
      // Nothing may escape into Fast DDS.
    }
  }

  // Returns once data were signalled since the last return (or Wake was called); clears the signal.
  void Wait() {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait(lock, [&] { return pending_; });
    pending_ = false;
  }

  void Wake() noexcept {
    try {
      std::lock_guard<std::mutex> lock(mutex_);
      pending_ = true;
    } catch (...) {
      // std::mutex::lock throws only on a broken system; never let it escape into Fast DDS.
    }
    cv_.notify_all();
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  bool pending_ = false;
};

}  // namespace vpr::matcher
