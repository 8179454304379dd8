// vpr_bench_service: vpr-matcher as a service, measured from a client (MatcherClient) over loopback DDS.
//
// What: the real vpr-matcher executable is started as a child process on a DDS domain of its own (the
// first free /tmp/vpr_dds_domain_N.lock, as the integration tests claim them), with a vocabulary this
// benchmark writes (random V x K centroids: the matcher only uses the vocabulary's id, V and K). One
// MatcherClient (loopback profile, vpr::dds::Participant defaults) then measures, in this order:
//  1. Round trip of a query: SendQuery (descriptor built and published) -> WaitQuery returns (answer
//     received, decoded and merged), one at a time, against --references enrolled references, after
//     the handshake and --warmup queries that are not counted. Nearest-rank p50/p90/p99 in ms, the
//     answers' own match_ms (matcher: sample receipt -> answer ready, i.e. validation + search) and
//     round trip p50 - match_ms p50: what DDS, the client and the dispatch add (target <= 2 ms).
//  2. Queries/s with --query-window queries in flight (SendQuery ahead, WaitQuery the oldest).
//  3. Enrolment throughput: --enrolments descriptors streamed with SendEnrol, at most W unacknowledged
//     (for each W of --windows), from the first send to the last ENROLLED answer; only acknowledged
//     enrolments count (target >= 500 descriptors/s).
// Descriptors: synthetic (22-28 distinct words of V, values Gaussian, globally L2-normalised like
// `vpr encode`'s), or the real ones of --descriptors FILE (from `vpr encode`), cycled; the benchmark's
// vocabulary then takes the file's V and K and the messages carry its id.
// --secured LIST: the cost of DDS-Security (issue 10). Credentials for the matcher and the client (a
// mapper) are made per governance choice with deploy/security/make_credentials.sh ("shipped": its
// defaults), and --rounds rounds each run everything above unsecured and then once per choice, each run
// with a fresh matcher and client on the same domain, so a load change on the machine hits them alike;
// the table gives per choice the median over rounds of each run's round trip p50, queries/s and
// enrolments/s, and their ratios to the unsecured runs (targets: round trip <= 1.5x, throughput >= 0.65x).
// The matcher is stopped with SIGTERM at the end (SIGKILL after 10 s), and gets SIGTERM should this
// process die (PR_SET_PDEATHSIG): no process is left behind. /proc/loadavg is printed in the header:
// on a 2-core machine anything else running skews the tail. Missed targets are printed as MISSED; the
// exit code is 1 only when something failed (no matcher, a lost answer, the matcher's exit).
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <fstream>
#include <random>
#include <thread>

#include "bench_credentials.h"
#include "bench_domain.h"
#include "bench_stats.h"
#include "dds/dds_flags.h"
#include "io/descriptor_file.h"
#include "io/vocabulary_file.h"
#include "matcher_process.h"
#include "service_run.h"
#include "util/check.h"
#include "util/command_line.h"
#include "util/flag_checks.h"

namespace vpr::bench {
namespace {

namespace fs = std::filesystem;

void Row(const char* label, const std::string& p50, const std::string& p90, const std::string& p99,
         const std::string& target = "", const std::string& verdict = "") {
  std::printf("%-46s %9s %9s %9s  %-12s %s\n", label, p50.c_str(), p90.c_str(), p99.c_str(), target.c_str(),
              verdict.c_str());
}
std::string Fmt(double v, int decimals = 3) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

// What the benchmark is told.
struct ServiceBenchSettings {
  size_t references = 1000;                    // --references N: enrolled before the queries
  size_t queries = 500;                        // --queries N: sequential queries timed
  size_t warmup = 50;                          // --warmup N: queries before them, not counted
  size_t query_window = 8;                     // --query-window W: queries in flight for the queries/s row
  size_t enrolments = 5000;                    // --enrolments N: streamed per window
  std::vector<size_t> windows = {64, 256};     // --windows A,B: in-flight windows of the enrolment rows
  std::string descriptors;                     // --descriptors FILE: real descriptors instead of synthetic ones
  int matcher_threads = 2;                     // --matcher-threads T: vpr-matcher --threads
  bool durable = false;                        // --durable: the matcher runs with --database
  std::string db_dir;                          // --db-dir DIR: folder of the durable database; empty = temp folder
  std::string matcher = DefaultMatcherPath();  // --matcher PATH: vpr-matcher executable
  std::vector<std::string> secured;            // --secured LIST: governance choices compared with unsecured runs
  int rounds = 3;                              // --rounds N: interleaved rounds of the --secured comparison
  dds::DdsOptions dds;                         // --domain (default: the first free one, by lock file), profiles
};

void Bind(CLI::App& app, ServiceBenchSettings* s) {
  app.add_option("--references", s->references, "references enrolled before the queries")
      ->type_name("N")
      ->check(InRange(1, 100000000));
  app.add_option("--queries", s->queries, "sequential queries timed")->type_name("N")->check(InRange(1, 100000000));
  app.add_option("--warmup", s->warmup, "queries before them, not counted")->type_name("N");
  app.add_option("--query-window", s->query_window, "queries in flight for the queries/s row")
      ->type_name("W")
      ->check(InRange(1, 100000));
  app.add_option("--enrolments", s->enrolments, "enrolments streamed per window")->type_name("N");
  app.add_option("--windows", s->windows, "in-flight windows of the enrolment rows")
      ->type_name("A,B")
      ->delimiter(',')
      ->check(InRange(1, 100000));
  app.add_option("--descriptors", s->descriptors, "real descriptors (from `vpr encode`) instead of synthetic ones")
      ->type_name("FILE")
      ->check(InputFile());
  app.add_option("--matcher-threads", s->matcher_threads, "vpr-matcher --threads")->type_name("T");
  app.add_flag("--durable", s->durable,
               "the matcher runs with --database (every change journalled and fdatasynced before its answer; "
               "target >= 2000 enrolments/s); the file goes in --db-dir");
  app.add_option("--db-dir", s->db_dir, "folder of the durable database (default: the system temp folder)")
      ->type_name("DIR")
      ->check(InputFolder());
  app.add_option("--matcher", s->matcher, "vpr-matcher executable")->type_name("PATH")->check(InputFile());
  std::string known;
  for (const std::string& name : KnownGovernanceNames())
    if (name != "unsecured") known += (known.empty() ? "" : ", ") + name;
  app.add_option("--secured", s->secured,
                 "DDS-Security cost: compare unsecured runs with runs secured by these governance choices (" + known +
                     "; shipped = make_credentials.sh's defaults), credentials made at start")
      ->type_name("LIST")
      ->delimiter(',')
      ->check(OneOf(KnownGovernanceNames()));
  app.add_option("--rounds", s->rounds, "interleaved rounds of the --secured comparison")
      ->type_name("N")
      ->check(InRange(1, 100));
  s->dds.domain = ClaimDomain();
  dds::AddDdsFlags(app, &s->dds);
  app.final_callback([s] {
    VPR_CHECK(s->secured.empty() || s->dds.security_dir.empty(),
              "--secured makes its own credentials: leave out --security");
  });
}

// The table of one run (without --secured).
void PrintRun(const ServiceBenchSettings& settings, const ServiceMeasures& m, size_t pipelined) {
  const double enrol_target = settings.durable ? 2000 : 500;
  const double rt50 = Percentile(m.round_trip_ms, 0.5), m50 = Percentile(m.match_ms, 0.5);
  std::printf("discovery + handshake %.0f ms; %zu references enrolled (window 64) at %.0f/s\n\n", m.discovery_ms,
              settings.references, m.initial.per_second());
  Row("measure", "p50|value", "p90", "p99", "target", "");
  Row(detail::Concat("round trip, ms (", m.round_trip_ms.size(), " sequential queries)").c_str(), Fmt(rt50),
      Fmt(Percentile(m.round_trip_ms, 0.9)), Fmt(Percentile(m.round_trip_ms, 0.99)));
  Row("  matcher match_ms, ms (from the answers)", Fmt(m50), Fmt(Percentile(m.match_ms, 0.9)),
      Fmt(Percentile(m.match_ms, 0.99)));
  const bool rt_ok = rt50 - m50 <= 2.0;
  Row("  round trip - match_ms, p50, ms", Fmt(rt50 - m50), "", "", "<= 2 ms", rt_ok ? "ok" : "MISSED");
  Row(detail::Concat("queries/s, ", settings.query_window, " in flight (", pipelined, " queries)").c_str(),
      Fmt(m.queries_per_s, 0), "", "");
  Row("  CPU per query (matcher + client), us", Fmt(m.query_cpu_us, 0), "", "");
  for (size_t i = 0; i < settings.windows.size(); ++i) {
    const Stream& s = m.streams[i];
    const bool ok = s.per_second() >= enrol_target && s.failed == 0;
    Row(detail::Concat("enrolments/s, window ", settings.windows[i], " (", s.acknowledged, " acked, ", s.failed,
                       " failed)")
            .c_str(),
        Fmt(s.per_second(), 0), "", "", settings.durable ? ">= 2000/s" : ">= 500/s", ok ? "ok" : "MISSED");
    Row("  CPU per enrolment (matcher + client), us", Fmt(s.cpu_us(), 0), "", "");
  }
}

// What the --secured table compares: per run, the values of its rows.
struct RunValues {
  bool failed = false;  // the run threw (a lost answer, the matcher's crash): `failure` says why
  std::string failure;
  double handshake_ms = 0, round_trip_p50 = 0, match_p50 = 0, queries_per_s = 0, query_cpu_us = 0;
  std::vector<double> enrolments_per_s{}, enrolment_cpu_us{};  // per window
};
RunValues ValuesOf(const ServiceMeasures& m) {
  RunValues v{false, "", m.discovery_ms, Percentile(m.round_trip_ms, 0.5), Percentile(m.match_ms, 0.5),
              m.queries_per_s, m.query_cpu_us, {}, {}};
  for (const Stream& s : m.streams) {
    v.enrolments_per_s.push_back(s.per_second());
    v.enrolment_cpu_us.push_back(s.cpu_us());
  }
  return v;
}

// Over the runs that did not fail; callers make sure there is one.
double MedianOf(const std::vector<RunValues>& runs, const std::function<double(const RunValues&)>& value) {
  std::vector<double> all;
  for (const RunValues& r : runs)
    if (!r.failed) all.push_back(value(r));
  return Summarize(std::move(all)).median;
}

// "k of N runs failed, the first: ..." ("" when none did).
std::string Failures(const std::vector<RunValues>& runs) {
  size_t failed = 0;
  std::string first;
  for (const RunValues& r : runs)
    if (r.failed && failed++ == 0) first = r.failure;
  return failed == 0 ? "" : detail::Concat(failed, " of ", runs.size(), " runs failed, the first: ", first);
}

// The --secured tables: medians over rounds per governance choice, ratios to the unsecured runs; first
// the wall clock, then the CPU time (the matcher's and the client's) per request, which the machine's
// load moves far less: on a machine the services keep busy, throughput follows it.
void PrintComparison(const ServiceBenchSettings& settings, const std::vector<Governance>& choices,
                     const std::vector<std::vector<RunValues>>& runs) {
  const std::vector<RunValues>& base = runs.front();
  VPR_CHECK(std::any_of(base.begin(), base.end(), [](const RunValues& r) { return !r.failed; }),
            "every unsecured run failed: ", Failures(base));
  using Value = std::function<double(const RunValues&)>;
  // The median of `value` over the choice's runs and its ratio to the unsecured runs' median.
  auto of = [&](const std::vector<RunValues>& r, const Value& value) {
    const double m = MedianOf(r, value);
    return std::pair<double, double>{m, m / MedianOf(base, value)};
  };
  auto all_failed = [](const std::vector<RunValues>& r) {
    return std::all_of(r.begin(), r.end(), [](const RunValues& v) { return v.failed; });
  };
  std::printf("\nDDS-Security cost: median over %d rounds of each run's value; x = ratio to unsecured (targets: round "
              "trip <= 1.5x, queries/s and enrolments/s >= 0.65x)\n",
              settings.rounds);
  std::printf("%-18s %-50s %9s %8s %6s %9s %9s %6s", "governance", "protection (rtps/metadata/data)", "handshake",
              "rtt p50", "x", "match p50", "queries/s", "x");
  for (size_t w : settings.windows) std::printf(" %10s %6s", detail::Concat("enrol/s ", w).c_str(), "x");
  std::printf("\n");
  std::vector<std::string> notes;
  for (size_t g = 0; g < choices.size(); ++g) {
    const auto& r = runs[g];
    const std::string failures = Failures(r);
    if (!failures.empty()) notes.push_back(choices[g].name + ": " + failures);
    std::printf("%-18s %-50s", choices[g].name.c_str(), choices[g].Describe().c_str());
    if (all_failed(r)) {
      std::printf(" FAILED (every run; below)\n");
      continue;
    }
    const auto rtt = of(r, [](const RunValues& v) { return v.round_trip_p50; });
    const auto qps = of(r, [](const RunValues& v) { return v.queries_per_s; });
    bool met = rtt.second <= 1.5 && qps.second >= 0.65;
    std::printf(" %7.0fms %8.3f %6.2f %9.3f %9.0f %6.2f", MedianOf(r, [](const RunValues& v) { return v.handshake_ms; }),
                rtt.first, rtt.second, MedianOf(r, [](const RunValues& v) { return v.match_p50; }), qps.first,
                qps.second);
    for (size_t i = 0; i < settings.windows.size(); ++i) {
      const auto e = of(r, [i](const RunValues& v) { return v.enrolments_per_s[i]; });
      met = met && e.second >= 0.65;
      std::printf(" %10.0f %6.2f", e.first, e.second);
    }
    std::printf("%s%s\n", g == 0 ? "" : (met ? "  ok" : "  MISSED"), failures.empty() ? "" : "  (runs FAILED: below)");
  }
  std::printf("\nCPU time of the matcher and the client per request (us), median over rounds; x = the unsecured "
              "runs' over this one's: the throughput the CPU allows, relative (target >= 0.65x)\n");
  std::printf("%-18s %-50s %11s %6s", "governance", "protection (rtps/metadata/data)", "cpu/query", "x");
  for (size_t w : settings.windows) std::printf(" %12s %6s", detail::Concat("cpu/enrol ", w).c_str(), "x");
  std::printf("\n");
  for (size_t g = 0; g < choices.size(); ++g) {
    const auto& r = runs[g];
    std::printf("%-18s %-50s", choices[g].name.c_str(), choices[g].Describe().c_str());
    if (all_failed(r)) {
      std::printf(" FAILED (every run)\n");
      continue;
    }
    const auto q = of(r, [](const RunValues& v) { return v.query_cpu_us; });
    bool met = 1 / q.second >= 0.65;
    std::printf(" %11.0f %6.2f", q.first, 1 / q.second);
    for (size_t i = 0; i < settings.windows.size(); ++i) {
      const auto e = of(r, [i](const RunValues& v) { return v.enrolment_cpu_us[i]; });
      met = met && 1 / e.second >= 0.65;
      std::printf(" %12.0f %6.2f", e.first, 1 / e.second);
    }
    std::printf("%s\n", g == 0 ? "" : (met ? "  ok" : "  MISSED"));
  }
  for (const std::string& note : notes) std::printf("FAILED %s\n", note.c_str());
}

// The last line the matcher wrote (after a crash: Fast DDS's assertion or the signal).
std::string LastLine(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last;
}

int Run(const ServiceBenchSettings& settings) {
  const int domain = settings.dds.domain;

  // Descriptors: a pool of references and one of queries (disjoint when synthetic).
  int V = 128, K = 384;
  ServiceWorkload w;
  std::string what;
  if (!settings.descriptors.empty()) {
    DescriptorSet set = ReadDescriptorSet(settings.descriptors);
    VPR_CHECK(!set.descriptors.empty(), "--descriptors ", settings.descriptors, " holds no descriptor");
    V = set.V;
    K = set.K;
    w.reference_pool = set.descriptors;
    w.query_pool = std::move(set.descriptors);
    what = detail::Concat(w.reference_pool.size(), " real descriptors of ", settings.descriptors, ", cycled");
  } else {
    std::mt19937 rng(20190401);
    for (size_t i = 0; i < 1000; ++i) w.reference_pool.push_back(RandomDescriptor(V, K, rng));
    for (size_t i = 0; i < 200; ++i) w.query_pool.push_back(RandomDescriptor(V, K, rng));
    what = "synthetic, 22-28 words, values normalised";
  }
  size_t words = 0;
  for (const auto& d : w.query_pool) words += d.words.size();

  // The matcher's vocabulary: random centroids of the descriptors' V and K (only id, V, K are used).
  const fs::path tmp = fs::temp_directory_path() / ("vpr_bench_service_" + std::to_string(::getpid()));
  fs::create_directories(tmp);
  std::mt19937 rng(7);
  std::normal_distribution<float> centroid(0.f, 1.f);
  std::vector<float> centroids(static_cast<size_t>(V) * K);
  for (float& c : centroids) c = centroid(rng);
  Vocabulary vocabulary(VocabularyInfo{"bench", "bench", 200, 1.f}, V, K, std::move(centroids));
  w.vocabulary_file = (tmp / "bench.vocab").string();
  WriteVocabulary(w.vocabulary_file, vocabulary);
  w.vocabulary_id = vocabulary.id();

  const std::string threads = std::to_string(settings.matcher_threads);
  std::printf("vpr_bench_service: vpr-matcher (--threads %s) over loopback DDS, domain %d, V=%d K=%d\n",
              threads.c_str(), domain, V, K);
  std::printf("descriptors: %s, mean %.1f words per query; %u cores; load average %s (start)\n", what.c_str(),
              static_cast<double>(words) / static_cast<double>(w.query_pool.size()),
              std::thread::hardware_concurrency(), LoadAverage().c_str());

  const fs::path db_dir = settings.db_dir.empty() ? tmp : fs::path(settings.db_dir);
  const std::string db = (db_dir / ("vpr_bench_service_" + std::to_string(::getpid()) + ".vprdb")).string();
  const std::vector<std::string> db_files{db, db + ".journal", db + ".journal.prev", db + ".tmp", db + ".journal.tmp"};
  auto remove_db = [&] {
    for (const std::string& file : db_files) fs::remove(file);
  };
  w.references = settings.references;
  w.queries = settings.queries;
  w.warmup = settings.warmup;
  w.query_window = settings.query_window;
  w.pipelined = std::max<size_t>(settings.queries, 1000);
  w.enrolments = settings.enrolments;
  w.windows = settings.windows;
  w.matcher = settings.matcher;
  w.matcher_args = {"--id", "bench-matcher", "--threads", threads};
  if (settings.durable) {
    w.matcher_args.insert(w.matcher_args.end(), {"--database", db});
    std::printf("durable: --database %s (journal %s.journal, fdatasync before every answer)\n", db.c_str(),
                db.c_str());
  }
  w.dds = settings.dds;
  w.matcher_security_dir = settings.dds.security_dir;
  w.log = (tmp / "matcher.log").string();

  auto measure = [&](const ServiceWorkload& workload) {
    const ServiceMeasures m = MeasureService(workload);
    VPR_CHECK(m.matcher_exit == 0, "vpr-matcher exited with ", m.matcher_exit, "; log in ", workload.log);
    if (settings.durable) remove_db();  // the next run starts from an empty database too
    return m;
  };
  if (settings.secured.empty()) {
    const ServiceMeasures m = measure(w);
    PrintRun(settings, m, w.pipelined);
    // What the matcher's checkpoints cost (durable mode): its own log lines.
    std::ifstream log(w.log);
    for (std::string line; std::getline(log, line);)
      if (line.find("checkpoint") != std::string::npos) std::printf("matcher: %s\n", line.c_str());
  } else {
    VPR_CHECK(HaveOpenssl(), "--secured needs openssl (Debian: openssl) for make_credentials.sh");
    std::vector<Governance> choices{FindGovernance("unsecured")};
    for (const std::string& name : settings.secured)
      if (name != "unsecured") choices.push_back(FindGovernance(name));
    for (size_t g = 1; g < choices.size(); ++g)
      MakeCredentials(choices[g], (tmp / choices[g].name).string(), {"bench-matcher:matcher", "bench-client:mapper"});
    std::vector<std::vector<RunValues>> runs(choices.size());
    for (int round = 1; round <= settings.rounds; ++round) {
      for (size_t g = 0; g < choices.size(); ++g) {
        ServiceWorkload secured = w;
        // The matcher and the client: each its own participant folder of the same deployment.
        const std::string folder = (tmp / choices[g].name / "participants").string();
        secured.dds.security_dir = choices[g].secured ? folder + "/bench-client" : "none";
        secured.matcher_security_dir = choices[g].secured ? folder + "/bench-matcher" : "none";
        try {
          runs[g].push_back(ValuesOf(measure(secured)));
        } catch (const Error& e) {
          RunValues failed;
          failed.failed = true;
          failed.failure = std::string(e.what()) + "; the matcher's last line: " + LastLine(secured.log);
          runs[g].push_back(failed);
          std::printf("round %d %-18s FAILED: %s\n", round, choices[g].name.c_str(), failed.failure.c_str());
          std::fflush(stdout);
          continue;
        }
        const RunValues& v = runs[g].back();
        std::printf("round %d %-18s handshake %5.0f ms, round trip p50 %.3f ms, queries/s %.0f (cpu %.0f us), "
                    "enrolments/s",
                    round, choices[g].name.c_str(), v.handshake_ms, v.round_trip_p50, v.queries_per_s, v.query_cpu_us);
        for (size_t i = 0; i < v.enrolments_per_s.size(); ++i)
          std::printf(" %.0f (cpu %.0f us)", v.enrolments_per_s[i], v.enrolment_cpu_us[i]);
        std::printf("\n");
        std::fflush(stdout);
      }
    }
    PrintComparison(settings, choices, runs);
  }
  std::printf("load average %s (end)\n", LoadAverage().c_str());
  if (settings.durable && db_dir != tmp) remove_db();
  fs::remove_all(tmp);
  return 0;
}

}  // namespace
}  // namespace vpr::bench

int main(int argc, char** argv) {
  CLI::App app{"vpr-matcher over loopback DDS: query round trip, queries/s, enrolment throughput; with --secured, "
               "secured vs unsecured.",
               "vpr_bench_service"};
  vpr::SetUpCommandLine(app);
  vpr::bench::ServiceBenchSettings settings;
  try {
    vpr::bench::Bind(app, &settings);  // claims a DDS domain
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vpr_bench_service: error: %s\n", e.what());
    return 1;
  }
  return vpr::RunMain(app, argc, argv, [&] { return vpr::bench::Run(settings); });
}
