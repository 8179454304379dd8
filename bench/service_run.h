// One run of vpr_bench_service's measurements against one vpr-matcher child process: discovery, the
// references enrolled, sequential query round trips, queries/s in flight, enrolment streams
// (bench/service_bench.cc describes each). Several runs (secured and not) make its comparison table.
#pragma once

#include <random>
#include <string>
#include <vector>

#include "dds/participant.h"
#include "vlad/vlad_descriptor.h"

namespace vpr::bench {

// What one run does.
struct ServiceWorkload {
  size_t references = 1000;              // enrolled (window 64) before the queries
  size_t queries = 500;                  // sequential queries timed
  size_t warmup = 50;                    // queries before them, not counted
  size_t query_window = 8;               // queries in flight for queries/s
  size_t pipelined = 1000;               // queries sent for queries/s
  size_t enrolments = 5000;              // streamed per window
  std::vector<size_t> windows = {64, 256};  // in-flight windows of the enrolment streams
  std::vector<VladDescriptor> reference_pool, query_pool;  // cycled; query answers must count `references`
  std::string vocabulary_file;           // the matcher's --vocab
  std::string vocabulary_id;             // its id, which the messages carry
  std::string matcher;                   // vpr-matcher executable
  std::vector<std::string> matcher_args;  // after --vocab FILE and the DDS flags: --threads, --database, ...
  dds::DdsOptions dds;                   // the client's; the matcher gets its domain and profile
  std::string matcher_security_dir;      // the matcher's --security; empty = none given
  std::string log;                       // the matcher's output
};

// Enrolments acknowledged by the matcher.
struct Stream {
  size_t acknowledged = 0, failed = 0;
  double ms = 0;
  double cpu_ms = 0;  // CPU time of the matcher and this process together meanwhile
  double per_second() const { return ms > 0 ? 1000.0 * static_cast<double>(acknowledged) / ms : 0; }
  double cpu_us() const { return acknowledged > 0 ? 1000.0 * cpu_ms / static_cast<double>(acknowledged) : 0; }
};

struct ServiceMeasures {
  double discovery_ms = 0;            // client created -> matcher discovered (secured: handshake too)
  Stream initial;                     // the references
  std::vector<double> round_trip_ms;  // per sequential query
  std::vector<double> match_ms;       // the answers' own match_ms
  double queries_per_s = 0;           // with `query_window` in flight
  double query_cpu_us = 0;            // meanwhile, CPU time of the matcher and this process per query
  std::vector<Stream> streams;        // per window
  int matcher_exit = -1;              // after SIGTERM: 0 when it stopped cleanly
};

// Starts the matcher, measures, stops it. Throws vpr::Error when the matcher is not discovered, an
// answer is lost or reports another database size.
ServiceMeasures MeasureService(const ServiceWorkload& workload);

// Synthetic descriptor: 22-28 distinct word ids of V (ascending), Gaussian values, unit L2 norm (like
// `vpr encode`'s globally normalised ones).
VladDescriptor RandomDescriptor(int V, int K, std::mt19937& rng);

}  // namespace vpr::bench
