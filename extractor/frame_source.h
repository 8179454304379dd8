// An input of the extractor: something that delivers Frames into the pipeline's queue.
#pragma once

#include "util/bounded_queue.h"
#include "extractor/frame.h"
#include "extractor/source_stats.h"

namespace vpr::extractor {

using FrameQueue = BoundedQueue<Frame>;

// Start() and Stop() are called from the service thread only; frames arrive from the source's own
// thread (folder, video) or the middleware's listener thread (DDS cameras).
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // Begins delivering frames. Throws vpr::Error naming the input when it cannot start.
  virtual void Start() = 0;
  // Stops delivering (a reader waiting for queue space gives up once the queue is closed); joins
  // its thread or deletes its DDS readers. Idempotent.
  virtual void Stop() = 0;
  // True once a finite input (folder, video file) has delivered its last frame, or a camera device
  // stopped giving frames. Never true for a DDS camera.
  virtual bool done() const = 0;
};

}  // namespace vpr::extractor
