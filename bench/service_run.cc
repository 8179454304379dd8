#include "service_run.h"

#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>

#include "bench_stats.h"
#include "matcher_client.h"
#include "matcher_process.h"
#include "util/check.h"

namespace vpr::bench {

namespace {

using client::Millis;
constexpr Millis kTimeout{15000};

// CPU time of this process (every thread: the client's DDS threads too), in ms.
double ProcessCpuMs() {
  timespec t{};
  ::clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) / 1e6;
}

// CPU time of the matcher and this process together, in ms: what an operation costs whatever else the
// machine runs (the wall-clock rates move with the load).
double CpuMs(const MatcherProcess& matcher) { return matcher.CpuMs() + ProcessCpuMs(); }

// Enrols pool[0..n) (cycled) as frames first_frame.., at most `window` unacknowledged at a time.
Stream StreamEnrolments(client::MatcherClient& c, const MatcherProcess& matcher, const std::vector<VladDescriptor>& pool,
                        size_t n, size_t window, int64_t first_frame) {
  Stream s;
  const double cpu_start = CpuMs(matcher);
  std::deque<uint64_t> in_flight;
  auto collect_oldest = [&] {
    try {
      c.WaitEnrolled(in_flight.front(), kTimeout);
      ++s.acknowledged;
    } catch (const Error& e) {
      if (s.failed++ == 0) std::fprintf(stderr, "vpr_bench_service: enrolment failed: %s\n", e.what());
    }
    in_flight.pop_front();
  };
  Stopwatch clock;
  for (size_t i = 0; i < n; ++i) {
    if (in_flight.size() >= window) collect_oldest();
    const int64_t frame = first_frame + static_cast<int64_t>(i);
    in_flight.push_back(c.SendEnrol(pool[i % pool.size()], {"bench", frame, 0, ""}, kTimeout));
  }
  while (!in_flight.empty()) collect_oldest();
  s.ms = clock.ElapsedMs();
  s.cpu_ms = CpuMs(matcher) - cpu_start;
  return s;
}

}  // namespace

VladDescriptor RandomDescriptor(int V, int K, std::mt19937& rng) {
  std::uniform_int_distribution<int> count(22, 28);
  std::vector<WordId> all(V);
  for (int u = 0; u < V; ++u) all[u] = u;
  std::shuffle(all.begin(), all.end(), rng);
  VladDescriptor d;
  d.V = V;
  d.K = K;
  d.words.assign(all.begin(), all.begin() + count(rng));
  std::sort(d.words.begin(), d.words.end());
  std::normal_distribution<float> value(0.f, 1.f);
  d.values.resize(d.words.size() * K);
  double sq = 0;
  for (float& v : d.values) {
    v = value(rng);
    sq += double(v) * v;
  }
  const float inv = static_cast<float>(1.0 / std::sqrt(sq));
  for (float& v : d.values) v *= inv;
  return d;
}

ServiceMeasures MeasureService(const ServiceWorkload& w) {
  std::vector<std::string> args{"--vocab", w.vocabulary_file, "--domain", std::to_string(w.dds.domain), "--dds-profile",
                                w.dds.profile};
  if (!w.dds.profiles_file.empty()) args.insert(args.end(), {"--dds-profiles", w.dds.profiles_file});
  if (!w.matcher_security_dir.empty()) args.insert(args.end(), {"--security", w.matcher_security_dir});
  args.insert(args.end(), w.matcher_args.begin(), w.matcher_args.end());
  MatcherProcess matcher(w.matcher, args, w.log);
  client::ClientOptions options;
  options.dds = w.dds;
  options.vocabulary_id = w.vocabulary_id;
  options.name = "vpr-bench-service";
  // Both request writers readied by the handshake (a secured endpoint matches only after it).
  options.topics = {client::RequestTopic::kEnrolments, client::RequestTopic::kQueries};
  client::MatcherClient c(options);
  VPR_CHECK(c.UsesProfileTransportsOnly(), "the client participant did not load the loopback profile");
  ServiceMeasures m;
  Stopwatch discovery;
  VPR_CHECK(c.WaitForMatcher(kTimeout), "vpr-matcher was not discovered on domain ", w.dds.domain, " within ",
            kTimeout.count(), " ms; its log is ", w.log);
  m.discovery_ms = discovery.ElapsedMs();

  m.initial = StreamEnrolments(c, matcher, w.reference_pool, w.references, 64, 0);
  VPR_CHECK(m.initial.acknowledged == w.references, "only ", m.initial.acknowledged, " of ", w.references,
            " references were enrolled");

  // 1. Sequential round trips.
  for (size_t i = 0; i < w.warmup + w.queries; ++i) {
    const VladDescriptor& q = w.query_pool[i % w.query_pool.size()];
    Stopwatch clock;
    const uint64_t seq = c.SendQuery(q, client::QueryOptions{}, kTimeout);
    const client::QueryAnswer a = c.WaitQuery(seq, kTimeout);
    const double ms = clock.ElapsedMs();
    VPR_CHECK(a.database_size == w.references, "the matcher answered with ", a.database_size, " references, not ",
              w.references);
    if (i < w.warmup) continue;
    m.round_trip_ms.push_back(ms);
    m.match_ms.push_back(a.match_ms);
  }

  // 2. Queries in flight.
  std::deque<uint64_t> in_flight;
  const double query_cpu_start = CpuMs(matcher);
  Stopwatch qclock;
  for (size_t i = 0; i < w.pipelined; ++i) {
    if (in_flight.size() >= w.query_window) {
      c.WaitQuery(in_flight.front(), kTimeout);
      in_flight.pop_front();
    }
    in_flight.push_back(c.SendQuery(w.query_pool[i % w.query_pool.size()], client::QueryOptions{}, kTimeout));
  }
  while (!in_flight.empty()) {
    c.WaitQuery(in_flight.front(), kTimeout);
    in_flight.pop_front();
  }
  m.queries_per_s = 1000.0 * static_cast<double>(w.pipelined) / qclock.ElapsedMs();
  m.query_cpu_us = 1000.0 * (CpuMs(matcher) - query_cpu_start) / static_cast<double>(w.pipelined);

  // 3. Enrolment streams.
  int64_t frame = static_cast<int64_t>(w.references);
  for (size_t window : w.windows) {
    m.streams.push_back(StreamEnrolments(c, matcher, w.reference_pool, w.enrolments, window, frame));
    frame += static_cast<int64_t>(w.enrolments);
  }
  m.matcher_exit = matcher.Stop();
  return m;
}

}  // namespace vpr::bench
