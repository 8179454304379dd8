// Fast DDS's own log entries, routed through vpr. A bounded reader (dds/decode_guard.h) that receives a
// sample larger than its type's maximum drops it inside Fast DDS, which only logs an error ("Change
// payload size of N bytes is larger than the history payload size of M bytes"); the application never
// sees the sample. Routed here, those entries are counted (a matcher reports them in its status's
// refused_samples) and printed at most once per second with the count; every other entry is printed
// as Fast DDS would (to stderr, without colours).
#pragma once

#include <cstdint>

namespace vpr::dds {

// Replaces Fast DDS's default log consumer; idempotent, thread-safe. Call once at start-up.
void RouteMiddlewareLog();

// Samples Fast DDS dropped in this process for being larger than their type's maximum, since
// RouteMiddlewareLog (Fast DDS logs asynchronously: the count may lag the drop by a few ms).
uint64_t OversizedSamplesDropped();

}  // namespace vpr::dds
