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
// The matcher is stopped with SIGTERM at the end (SIGKILL after 10 s), and gets SIGTERM should this
// process die (PR_SET_PDEATHSIG): no process is left behind. /proc/loadavg is printed in the header:
// on a 2-core machine anything else running skews the tail. Missed targets are printed as MISSED; the
// exit code is 1 only when something failed (no matcher, a lost answer, the matcher's exit).
#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <random>
#include <thread>

#include "bench_domain.h"
#include "bench_stats.h"
#include "dds/dds_flags.h"
#include "io/descriptor_file.h"
#include "io/vocabulary_file.h"
#include "matcher_client.h"
#include "util/check.h"
#include "util/command_line.h"
#include "util/flag_checks.h"

namespace vpr::bench {
namespace {

using client::Millis;
namespace fs = std::filesystem;

constexpr Millis kTimeout{15000};

std::string DefaultMatcherPath() {
#ifdef VPR_MATCHER_EXE
  if (fs::exists(VPR_MATCHER_EXE)) return VPR_MATCHER_EXE;
#endif
  // Next to the benchmark in the build tree: build/bench/ -> build/matcher/vpr-matcher.
  const fs::path self = fs::read_symlink("/proc/self/exe");
  return (self.parent_path().parent_path() / "matcher" / "vpr-matcher").string();
}

// vpr-matcher as a child process, output to a log file; SIGTERM (then SIGKILL) on destruction.
class MatcherProcess {
 public:
  MatcherProcess(const std::string& exe, std::vector<std::string> args, const std::string& log) {
    VPR_CHECK(::access(exe.c_str(), X_OK) == 0, "vpr-matcher not found at ", exe,
              " (build it: ninja vpr-matcher, or pass --matcher PATH)");
    args.insert(args.begin(), exe);
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    const int log_fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    VPR_CHECK(log_fd >= 0, "cannot create the matcher log ", log);
    const pid_t parent = ::getpid();
    pid_ = ::fork();
    if (pid_ == 0) {
      ::prctl(PR_SET_PDEATHSIG, SIGTERM);
      if (::getppid() != parent) ::_exit(126);
      ::dup2(log_fd, 1);
      ::dup2(log_fd, 2);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
    ::close(log_fd);
    VPR_CHECK(pid_ > 0, "cannot fork to start ", exe);
  }
  ~MatcherProcess() { Stop(); }
  MatcherProcess(const MatcherProcess&) = delete;
  MatcherProcess& operator=(const MatcherProcess&) = delete;

  // Exit status once stopped (clean stop: 0).
  int Stop() {
    if (pid_ <= 0) return status_;
    ::kill(pid_, SIGTERM);
    if (!WaitExit(10000)) {
      ::kill(pid_, SIGKILL);
      WaitExit(10000);
    }
    pid_ = -1;
    return status_;
  }

 private:
  bool WaitExit(int timeout_ms) {
    for (int waited = 0; waited <= timeout_ms; waited += 5) {
      int s = 0;
      if (::waitpid(pid_, &s, WNOHANG) == pid_) {
        status_ = WIFEXITED(s) ? WEXITSTATUS(s) : 128 + WTERMSIG(s);
        return true;
      }
      std::this_thread::sleep_for(Millis(5));
    }
    return false;
  }
  pid_t pid_ = -1;
  int status_ = -1;
};

// Synthetic descriptor: `words` distinct word ids of V (ascending), Gaussian values, unit L2 norm.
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

struct Stream {
  size_t acknowledged = 0, failed = 0;
  double ms = 0;
  double per_second() const { return ms > 0 ? 1000.0 * static_cast<double>(acknowledged) / ms : 0; }
};

// Enrols descriptors[first..first+n) (cycled), at most `window` unacknowledged at a time.
Stream StreamEnrolments(client::MatcherClient& c, const std::vector<VladDescriptor>& pool, size_t n, size_t window,
                        int64_t first_frame) {
  Stream s;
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
  return s;
}

std::string LoadAverage() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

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
  s->dds.domain = ClaimDomain();
  dds::AddDdsFlags(app, &s->dds);
}

int Run(const ServiceBenchSettings& settings) {
  const size_t references = settings.references, queries = settings.queries;
  const size_t warmup = settings.warmup, query_window = settings.query_window;
  const size_t enrolments = settings.enrolments;
  const std::vector<size_t>& windows = settings.windows;
  const std::string& matcher_exe = settings.matcher;
  const int domain = settings.dds.domain;

  // Descriptors: a pool of references and one of queries (disjoint when synthetic).
  int V = 128, K = 384;
  std::vector<VladDescriptor> ref_pool, query_pool;
  std::string what;
  if (!settings.descriptors.empty()) {
    DescriptorSet set = ReadDescriptorSet(settings.descriptors);
    VPR_CHECK(!set.descriptors.empty(), "--descriptors ", settings.descriptors, " holds no descriptor");
    V = set.V;
    K = set.K;
    ref_pool = set.descriptors;
    query_pool = std::move(set.descriptors);
    what = detail::Concat(ref_pool.size(), " real descriptors of ", settings.descriptors, ", cycled");
  } else {
    std::mt19937 rng(20190401);
    for (size_t i = 0; i < 1000; ++i) ref_pool.push_back(RandomDescriptor(V, K, rng));
    for (size_t i = 0; i < 200; ++i) query_pool.push_back(RandomDescriptor(V, K, rng));
    what = "synthetic, 22-28 words, values normalised";
  }
  size_t words = 0;
  for (const auto& d : query_pool) words += d.words.size();

  // The matcher's vocabulary: random centroids of the descriptors' V and K (only id, V, K are used).
  const fs::path tmp = fs::temp_directory_path() / ("vpr_bench_service_" + std::to_string(::getpid()));
  fs::create_directories(tmp);
  std::mt19937 rng(7);
  std::normal_distribution<float> centroid(0.f, 1.f);
  std::vector<float> centroids(static_cast<size_t>(V) * K);
  for (float& c : centroids) c = centroid(rng);
  Vocabulary vocabulary(VocabularyInfo{"bench", "bench", 200, 1.f}, V, K, std::move(centroids));
  WriteVocabulary((tmp / "bench.vocab").string(), vocabulary);

  const std::string threads = std::to_string(settings.matcher_threads);
  std::printf("vpr_bench_service: vpr-matcher (--threads %s) over loopback DDS, domain %d, V=%d K=%d\n",
              threads.c_str(), domain, V, K);
  std::printf("descriptors: %s, mean %.1f words per query; %u cores; load average %s (start)\n", what.c_str(),
              static_cast<double>(words) / static_cast<double>(query_pool.size()),
              std::thread::hardware_concurrency(), LoadAverage().c_str());

  const bool durable = settings.durable;
  const fs::path db_dir = settings.db_dir.empty() ? tmp : fs::path(settings.db_dir);
  const std::string db = (db_dir / ("vpr_bench_service_" + std::to_string(::getpid()) + ".vprdb")).string();
  std::vector<std::string> matcher_args{"--vocab",       (tmp / "bench.vocab").string(),
                                        "--domain",      std::to_string(domain),
                                        "--dds-profile", settings.dds.profile,
                                        "--id",          "bench-matcher",
                                        "--threads",     threads};
  if (!settings.dds.profiles_file.empty())
    matcher_args.insert(matcher_args.end(), {"--dds-profiles", settings.dds.profiles_file});
  if (!settings.dds.security_dir.empty())
    matcher_args.insert(matcher_args.end(), {"--security", settings.dds.security_dir});
  if (durable) {
    matcher_args.insert(matcher_args.end(), {"--database", db});
    std::printf("durable: --database %s (journal %s.journal, fdatasync before every answer)\n", db.c_str(),
                db.c_str());
  }
  const double enrol_target = durable ? 2000 : 500;
  {
    MatcherProcess matcher(matcher_exe, matcher_args, (tmp / "matcher.log").string());
    client::ClientOptions options;
    options.dds = settings.dds;
    options.vocabulary_id = vocabulary.id();
    options.name = "vpr-bench-service";
    client::MatcherClient c(options);
    VPR_CHECK(c.UsesProfileTransportsOnly(), "the client participant did not load the loopback profile");
    Stopwatch discovery;
    VPR_CHECK(c.WaitForMatcher(kTimeout), "vpr-matcher was not discovered on domain ", domain, " within ",
              kTimeout.count(), " ms; its log is ", (tmp / "matcher.log").string());
    const double discovery_ms = discovery.ElapsedMs();

    const Stream initial = StreamEnrolments(c, ref_pool, references, 64, 0);
    VPR_CHECK(initial.acknowledged == references, "only ", initial.acknowledged, " of ", references,
              " references were enrolled");

    // 1. Sequential round trips.
    std::vector<double> round_trip, match_ms;
    for (size_t i = 0; i < warmup + queries; ++i) {
      const VladDescriptor& q = query_pool[i % query_pool.size()];
      Stopwatch clock;
      const uint64_t seq = c.SendQuery(q, client::QueryOptions{}, kTimeout);
      const client::QueryAnswer a = c.WaitQuery(seq, kTimeout);
      const double ms = clock.ElapsedMs();
      VPR_CHECK(a.database_size == references, "the matcher answered with ", a.database_size, " references, not ",
                references);
      if (i < warmup) continue;
      round_trip.push_back(ms);
      match_ms.push_back(a.match_ms);
    }

    // 2. Queries in flight.
    std::deque<uint64_t> in_flight;
    const size_t pipelined = std::max<size_t>(queries, 1000);
    Stopwatch qclock;
    for (size_t i = 0; i < pipelined; ++i) {
      if (in_flight.size() >= query_window) {
        c.WaitQuery(in_flight.front(), kTimeout);
        in_flight.pop_front();
      }
      in_flight.push_back(c.SendQuery(query_pool[i % query_pool.size()], client::QueryOptions{}, kTimeout));
    }
    while (!in_flight.empty()) {
      c.WaitQuery(in_flight.front(), kTimeout);
      in_flight.pop_front();
    }
    const double queries_per_s = 1000.0 * static_cast<double>(pipelined) / qclock.ElapsedMs();

    // 3. Enrolment streams.
    std::vector<Stream> streams;
    int64_t frame = static_cast<int64_t>(references);
    for (size_t w : windows) {
      streams.push_back(StreamEnrolments(c, ref_pool, enrolments, w, frame));
      frame += static_cast<int64_t>(enrolments);
    }

    const double rt50 = Percentile(round_trip, 0.5), m50 = Percentile(match_ms, 0.5);
    std::printf("discovery + handshake %.0f ms; %zu references enrolled (window 64) at %.0f/s\n\n", discovery_ms,
                references, initial.per_second());
    Row("measure", "p50|value", "p90", "p99", "target", "");
    Row(detail::Concat("round trip, ms (", round_trip.size(), " sequential queries)").c_str(), Fmt(rt50),
        Fmt(Percentile(round_trip, 0.9)), Fmt(Percentile(round_trip, 0.99)));
    Row("  matcher match_ms, ms (from the answers)", Fmt(m50), Fmt(Percentile(match_ms, 0.9)),
        Fmt(Percentile(match_ms, 0.99)));
    const bool rt_ok = rt50 - m50 <= 2.0;
    Row("  round trip - match_ms, p50, ms", Fmt(rt50 - m50), "", "", "<= 2 ms", rt_ok ? "ok" : "MISSED");
    Row(detail::Concat("queries/s, ", query_window, " in flight (", pipelined, " queries)").c_str(),
        Fmt(queries_per_s, 0), "", "");
    for (size_t i = 0; i < windows.size(); ++i) {
      const bool ok = streams[i].per_second() >= enrol_target && streams[i].failed == 0;
      Row(detail::Concat("enrolments/s, window ", windows[i], " (", streams[i].acknowledged, " acked, ",
                         streams[i].failed, " failed)")
              .c_str(),
          Fmt(streams[i].per_second(), 0), "", "", durable ? ">= 2000/s" : ">= 500/s", ok ? "ok" : "MISSED");
    }
    const int stopped = matcher.Stop();
    if (stopped != 0) {
      std::fprintf(stderr, "vpr_bench_service: vpr-matcher exited with %d; log in %s\n", stopped,
                   (tmp / "matcher.log").string().c_str());
      return 1;
    }
  }
  // What the matcher's checkpoints cost (durable mode): its own log lines.
  {
    std::ifstream log(tmp / "matcher.log");
    for (std::string line; std::getline(log, line);)
      if (line.find("checkpoint") != std::string::npos) std::printf("matcher: %s\n", line.c_str());
  }
  std::printf("load average %s (end)\n", LoadAverage().c_str());
  if (durable && db_dir != tmp) {
    for (const std::string& file : {db, db + ".journal", db + ".journal.prev", db + ".tmp", db + ".journal.tmp"})
      fs::remove(file);
  }
  fs::remove_all(tmp);
  return 0;
}

}  // namespace
}  // namespace vpr::bench

int main(int argc, char** argv) {
  CLI::App app{"vpr-matcher over loopback DDS: query round trip, queries/s, enrolment throughput.",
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
