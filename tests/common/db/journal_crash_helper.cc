// vpr_journal_crash_helper: enrols references into a DurableDatabase from several threads and
// prints "ACK <id> <seed>" for each one as soon as Add has returned (so it is durable), for a test
// to kill -9 it mid-stream and check every printed id after reopening (journal_crash_test.cc).
// With --count it stops after that many and reports the durable rate on stderr, with the disk's
// fdatasync latency measured just before and after (it varies several-fold on shared disks), which
// makes it the journal's throughput probe too:
//   vpr_journal_crash_helper DIR [--threads 4] [--count 0 (until killed)] [--V 16] [--K 8] [--words 3]
//                                [--checkpoint-every 0 (records; 0: never)] [--syncs 4] [--quiet]
//                                [--journal-only (JournalWriter alone: no database, ids are sequence numbers)]
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "db/durable_database.h"
#include "db/seeded_reference.h"
#include "util/check.h"
#include "util/command_line.h"
#include "util/flag_checks.h"

namespace {

struct Args {
  std::string directory;         // DIR: where the database lives
  int threads = 4;               // --threads: enrolling threads
  long count = 0;                // --count: stop after this many (0: until killed)
  int V = 16, K = 8, words = 3;  // --V, --K, --words: the references' shape
  long checkpoint_every = 0;     // --checkpoint-every: records between checkpoints (0: never)
  int syncs = 4;                 // --syncs: fdatasyncs in flight at most
  bool quiet = false;            // --quiet: no ACK lines
  bool journal_only = false;     // --journal-only: JournalWriter alone (no database; ids are sequence numbers)
};

void Bind(CLI::App& app, Args* a) {
  app.add_option("DIR", a->directory, "folder of the database")->required()->check(vpr::InputFolder());
  app.add_option("--threads", a->threads, "enrolling threads")->check(vpr::InRange(1, 256));
  app.add_option("--count", a->count, "stop after this many (0: until killed)")->check(vpr::InRange(0, 1L << 40));
  app.add_option("--V", a->V, "vocabulary size")->check(vpr::InRange(1, 1 << 20));
  app.add_option("--K", a->K, "descriptor dimension")->check(vpr::InRange(1, 1 << 20));
  app.add_option("--words", a->words, "words per reference, <= V")->check(vpr::InRange(0, 1 << 20));
  app.add_option("--checkpoint-every", a->checkpoint_every, "records between checkpoints (0: never)")
      ->check(vpr::InRange(0, 1L << 40));
  app.add_option("--syncs", a->syncs, "fdatasyncs in flight at most")->check(vpr::InRange(1, 64));
  app.add_flag("--quiet", a->quiet, "no ACK lines");
  app.add_flag("--journal-only", a->journal_only, "JournalWriter alone: no database, ids are sequence numbers");
  app.final_callback([a] { VPR_CHECK(a->words <= a->V, "--words must be <= --V"); });
}

// Median microseconds of one write(2) of `bytes` plus fdatasync, appending to a scratch file.
double SyncLatencyUs(const std::string& directory, size_t bytes) {
  const std::string path = directory + "/sync_probe.tmp";
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) return -1;
  const std::vector<char> data(bytes, 'x');
  std::vector<double> us;
  for (int i = 0; i < 21; ++i) {
    const auto start = std::chrono::steady_clock::now();
    if (::write(fd, data.data(), data.size()) != static_cast<ssize_t>(data.size()) || ::fdatasync(fd) != 0) break;
    us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count());
  }
  ::close(fd);
  ::unlink(path.c_str());
  if (us.empty()) return -1;
  std::nth_element(us.begin(), us.begin() + us.size() / 2, us.end());
  return us[us.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Enrols references into a DurableDatabase from several threads, printing ACK <id> <seed> once "
      "each is durable (the kill -9 test's subject, and the journal's throughput probe with --count).",
      "vpr_journal_crash_helper"};
  vpr::SetUpCommandLine(app);
  Args a;
  Bind(app, &a);
  if (const std::optional<int> exit = vpr::ParseCommandLine(app, argc, argv)) return *exit;
  vpr::DurableDatabaseOptions o;
  o.directory = a.directory;
  o.database.vocabulary_id = "vocab-crash";
  o.database.V = a.V;
  o.database.K = a.K;
  o.database.threads = 1;
  o.checkpoint_every_records = static_cast<uint64_t>(a.checkpoint_every);
  o.checkpoint_every_bytes = 0;
  o.background_checkpoints = a.checkpoint_every > 0;
  o.max_syncs_in_flight = a.syncs;
  try {
    // What one enrolment is: DurableDatabase::Add, or (--journal-only) encoding and appending the
    // same ADD record with the group-commit writer alone.
    std::unique_ptr<vpr::DurableDatabase> db;
    std::unique_ptr<vpr::JournalWriter> journal;
    std::function<uint64_t(const vpr::ReferenceInfo&, const vpr::VladDescriptor&)> enrol;
    if (a.journal_only) {
      std::filesystem::create_directories(a.directory);
      const std::string path = a.directory + "/journal_only.log";
      vpr::CreateJournalFile(path, vpr::JournalHeader{"vocab-crash", a.V, a.K, 1});
      journal = std::make_unique<vpr::JournalWriter>(path, a.syncs);
      enrol = [&journal, next_id = std::make_shared<std::atomic<uint64_t>>(1)](const vpr::ReferenceInfo& info,
                                                                                 const vpr::VladDescriptor& d) {
        vpr::ReferenceInfo with_id = info;
        with_id.id = (*next_id)++;
        journal->Append(vpr::EncodeJournalAdd(with_id, d));
        return with_id.id;
      };
    } else {
      db = std::make_unique<vpr::DurableDatabase>(o);
      enrol = [&db](const vpr::ReferenceInfo& info, const vpr::VladDescriptor& d) { return db->Add(info, d); };
    }
    // Descriptors made up front, so the rate measured is the journal's, not the generator's.
    std::vector<std::vector<vpr::VladDescriptor>> pool(a.threads);
    for (int t = 0; t < a.threads; ++t)
      for (int i = 0; i < 16; ++i) pool[t].push_back(vpr::testing::SeededDescriptor(t * 1000000 + i, a.V, a.K, a.words));
    const size_t record_bytes = 4 * static_cast<size_t>(a.words) * (a.K + 1) + 80;
    const double sync_before = a.count > 0 ? SyncLatencyUs(a.directory, record_bytes) : 0;
    std::atomic<long> taken{0};
    const auto start = std::chrono::steady_clock::now();
    std::vector<std::thread> threads;
    for (int t = 0; t < a.threads; ++t) {
      threads.emplace_back([&, t] {
        for (uint64_t i = 0;; ++i) {
          if (a.count > 0 && taken.fetch_add(1) >= a.count) return;
          // Seed of this reference: thread t's i-th; its descriptor is the pool's entry i % 16.
          const uint64_t seed = static_cast<uint64_t>(t) * 1000000 + i % 16;
          const vpr::ReferenceId id = enrol(vpr::testing::SeededInfo(seed), pool[t][i % 16]);
          if (a.quiet) continue;
          char line[64];
          const int n = std::snprintf(line, sizeof line, "ACK %llu %llu\n", static_cast<unsigned long long>(id),
                                      static_cast<unsigned long long>(seed));
          if (::write(STDOUT_FILENO, line, static_cast<size_t>(n)) != n) std::_Exit(3);  // reader gone
        }
      });
    }
    for (std::thread& t : threads) t.join();
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double sync_after = SyncLatencyUs(a.directory, record_bytes);
    std::fprintf(stderr,
                 "%ld durable %s (%d words x K=%d) from %d threads, %d syncs in flight, in %.3f s: %.0f/s "
                 "(write+fdatasync of one record alone: median %.0f us before, %.0f us after)\n",
                 a.count, a.journal_only ? "journal appends" : "enrolments", a.words, a.K, a.threads, a.syncs, s, static_cast<double>(a.count) / s, sync_before,
                 sync_after);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vpr_journal_crash_helper: %s\n", e.what());
    return 1;
  }
  return 0;
}
