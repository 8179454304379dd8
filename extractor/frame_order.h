// Each input's frames leave the worker pool in the order they were taken from the queue (frame
// order), whatever the worker count: the matcher's per-source sequence matching (docs/dds.md,
// Decisions) restarts on a frame that arrives after a later one. A worker that finishes a frame
// early parks its hand-over here until every earlier frame of that input has been handed over (or
// has failed: a failed frame releases its place at once and blocks nothing). Bounded: a worker whose
// frame is more than `max_waiting` places ahead waits; the worker holding the oldest frame never
// waits, so the pool cannot deadlock.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <vector>

namespace vpr::extractor {

class FrameOrder {
 public:
  using Release = std::function<void()>;

  // `sources`: the number of inputs; `max_waiting` >= 1: hand-overs parked per input, at most.
  FrameOrder(size_t sources, size_t max_waiting);

  // The next place of `source`'s order. Call in queue order (under the lock the pop takes).
  uint64_t Take(int source);
  // The frame at `place` of `source` is done: `release` (empty for a failed frame) runs once every
  // earlier place of the source is released, on this thread or on the worker that released the one
  // before; one source's releases run one at a time, in place order. Waits while `place` is more
  // than max_waiting places ahead of the oldest unreleased one.
  void Done(int source, uint64_t place, Release release);

 private:
  struct Source {
    uint64_t next_place = 0;          // Take's next
    uint64_t next_release = 0;        // the oldest place not released yet
    bool releasing = false;           // a thread is running this source's releases
    std::map<uint64_t, Release> parked;  // done, waiting for the earlier ones
  };

  const size_t max_waiting_;
  std::mutex mutex_;
  std::condition_variable released_;
  std::vector<Source> sources_;
};

}  // namespace vpr::extractor
