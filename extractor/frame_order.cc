#include "extractor/frame_order.h"

#include "util/check.h"

namespace vpr::extractor {

FrameOrder::FrameOrder(size_t sources, size_t max_waiting) : max_waiting_(max_waiting), sources_(sources) {
  VPR_CHECK(max_waiting >= 1, "FrameOrder needs max_waiting >= 1, got ", max_waiting);
}

uint64_t FrameOrder::Take(int source) {
  std::lock_guard<std::mutex> lock(mutex_);
  return sources_.at(source).next_place++;
}

void FrameOrder::Done(int source, uint64_t place, Release release) {
  std::unique_lock<std::mutex> lock(mutex_);
  Source& s = sources_.at(source);
  released_.wait(lock, [&] { return place - s.next_release <= max_waiting_; });
  s.parked.emplace(place, std::move(release));
  if (s.releasing) return;  // the thread releasing this source takes it when its turn comes
  s.releasing = true;
  for (auto it = s.parked.begin(); it != s.parked.end() && it->first == s.next_release; it = s.parked.begin()) {
    Release next = std::move(it->second);
    s.parked.erase(it);
    lock.unlock();
    if (next) next();  // outside the lock: a release may wait (the delivery window's room)
    lock.lock();
    ++s.next_release;
    released_.notify_all();
  }
  s.releasing = false;
}

}  // namespace vpr::extractor
