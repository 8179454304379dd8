#include "db_journal.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <thread>
#include <vector>

#include "bench_stats.h"
#include "db/durable_database.h"
#include "util/check.h"

namespace vpr::bench {

namespace {

namespace fs = std::filesystem;

constexpr double kTarget = 2000;  // enrolments/s, durable (issue: fleet-scale matcher)

// Appends `bytes` and fdatasyncs, `n` times, one after the other: what one journal record per sync costs.
double SyncsPerSecond(const std::string& path, size_t bytes, int n) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  VPR_CHECK(fd >= 0, "cannot create ", path);
  const std::vector<char> buffer(bytes, 'x');
  const Stopwatch clock;
  for (int i = 0; i < n; ++i) {
    VPR_CHECK(::write(fd, buffer.data(), buffer.size()) == static_cast<ssize_t>(buffer.size()), "write ", path);
    VPR_CHECK(::fdatasync(fd) == 0, "fdatasync ", path);
  }
  const double ms = clock.ElapsedMs();
  ::close(fd);
  fs::remove(path);
  return 1e3 * n / ms;
}

DurableDatabaseOptions OptionsIn(const fs::path& dir, int V, int K) {
  DurableDatabaseOptions o;
  o.directory = dir.string();
  o.database.vocabulary_id = "bench";
  o.database.V = V;
  o.database.K = K;
  o.database.threads = 1;
  o.checkpoint_every_records = 0;  // rows measure the journal, not snapshots
  o.checkpoint_every_bytes = 0;
  o.background_checkpoints = false;
  return o;
}

ReferenceInfo InfoOf(size_t i) {
  ReferenceInfo info;
  info.source = "robot-" + std::to_string(i % 8);
  info.frame = static_cast<int64_t>(i);
  info.stamp_ns = static_cast<int64_t>(i) * 100000000;
  return info;
}

struct Result {
  double per_second = 0;
  double bytes_per_record = 0;
};

// `threads` threads add [0, n) between them, each in batches of `batch` (1: Add).
Result Measure(const std::vector<VladDescriptor>& pool, const fs::path& dir, int V, int K, size_t n, int threads,
               size_t batch) {
  fs::remove_all(dir);
  DurableDatabase db(OptionsIn(dir, V, K));
  const uint64_t header = db.journal_bytes();
  std::atomic<size_t> next{0};
  auto work = [&] {
    for (;;) {
      const size_t first = next.fetch_add(batch);
      if (first >= n) return;
      const size_t last = std::min(n, first + batch);
      if (batch == 1) {
        db.Add(InfoOf(first), pool[first % pool.size()]);
        continue;
      }
      std::vector<ReferenceInfo> infos;
      std::vector<VladDescriptor> descriptors;
      for (size_t i = first; i < last; ++i) {
        infos.push_back(InfoOf(i));
        descriptors.push_back(pool[i % pool.size()]);
      }
      db.AddAll(infos, descriptors);
    }
  };
  const Stopwatch clock;
  std::vector<std::thread> pool_threads;
  for (int t = 1; t < threads; ++t) pool_threads.emplace_back(work);
  work();
  for (std::thread& t : pool_threads) t.join();
  const double ms = clock.ElapsedMs();
  VPR_CHECK(db.database().size() == n, "journal bench: ", db.database().size(), " of ", n, " enrolled");
  Result r;
  r.per_second = 1e3 * static_cast<double>(n) / ms;
  r.bytes_per_record = static_cast<double>(db.journal_bytes() - header) / static_cast<double>(n);
  return r;
}

}  // namespace

void RunJournalBench(const SyntheticDescriptors& references, int V, int K, size_t enrolments,
                     const std::string& folder) {
  const fs::path dir = fs::path(folder) / ("vpr_bench_db_journal_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::vector<VladDescriptor> pool;
  for (size_t i = 0; i < 500; ++i) pool.push_back(references.Reference(i));
  size_t bytes = 0;
  for (const VladDescriptor& d : pool) bytes += d.values.size() * sizeof(float);
  bytes /= pool.size();

  std::printf("\nDurable enrolment (journal in %s: each change written and fdatasynced before it returns), %zu "
              "enrolments per row\n",
              folder.c_str(), enrolments);
  std::printf("%-46s %12s %12s  %-10s %s\n", "mode", "enrolments/s", "B/record", "target", "");
  const double syncs = SyncsPerSecond((dir / "probe").string(), bytes, 300);
  std::printf("%-46s %12.0f %12zu  %-10s %s\n", "probe: write + fdatasync, one after the other", syncs, bytes, "", "");
  struct Mode {
    const char* name;
    int threads;
    size_t batch;
    bool judged;  // a way the product enrols (the one-at-a-time row is bounded by the probe above)
  };
  for (const Mode& m : {Mode{"Add, 1 thread (one sync per enrolment)", 1, 1, false},
                        Mode{"Add, 8 threads (group commit)", 8, 1, true},
                        Mode{"AddAll, 1 thread, batches of 32 (vpr-matcher)", 1, 32, true}}) {
    const Result r = Measure(pool, dir / "db", V, K, enrolments, m.threads, m.batch);
    const bool ok = r.per_second >= kTarget;
    std::printf("%-46s %12.0f %12.0f  %-10s %s\n", m.name, r.per_second, r.bytes_per_record,
                m.judged ? ">= 2000/s" : "(probe)", m.judged ? (ok ? "ok" : "MISSED") : "");
  }
  fs::remove_all(dir);
}

}  // namespace vpr::bench
