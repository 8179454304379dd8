// Identity of a client process on the answer topic.
#pragma once

#include <string>

namespace vpr::client {

// "<hostname>-<pid>-<8 random hex digits>": unique per process, and per MatcherClient within one
// (the random part), so answers are never taken by another client.
std::string MakeClientId();

}  // namespace vpr::client
