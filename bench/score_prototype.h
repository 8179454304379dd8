// A faster descriptor-pair Score, prototyped here to measure the gain before the library adopts it.
#pragma once

#include "vlad/vlad_descriptor.h"

namespace vpr::bench {

// Same value as vpr::Score up to float rounding (the sums are associated differently). The library's
// per-word dot product is one chain of dependent float additions, which the compiler may not reorder
// (no -ffast-math), so it runs at one add per FP-add latency; 16 partial sums let it vectorise.
float ScorePrototype(const VladDescriptor& a, const VladDescriptor& b);

}  // namespace vpr::bench
