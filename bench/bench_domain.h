// A DDS domain of the benchmark's own, claimed like the tests claim theirs (tests/common/testing/
// dds_domain.h): concurrent tests and benchmarks never share one.
#pragma once

namespace vpr::bench {

// The first DDS domain, from a pid-derived start, whose lock file /tmp/vpr_dds_domain_N.lock this
// process can flock (held until exit); each call claims another. Throws vpr::Error when all are taken.
int ClaimDomain();

}  // namespace vpr::bench
