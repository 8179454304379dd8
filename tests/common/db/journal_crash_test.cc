// kill -9 in the middle of enrolment: vpr_journal_crash_helper enrols from 4 threads (with a
// background checkpoint every 64 records, so the kill may land inside one) and prints each id once
// Add has returned; after SIGKILL at >= 200 acknowledgements, every printed id must be in the
// reopened database with its exact content, and no id may be handed out again.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <map>
#include <sstream>
#include <string>

#include "db/durable_database.h"
#include "db/journal_test_support.h"
#include "testing/test_support.h"

#ifndef VPR_JOURNAL_CRASH_HELPER
#error "VPR_JOURNAL_CRASH_HELPER must name the helper binary"
#endif

namespace vpr {
namespace {

using testing::SameReference;
using testing::SeededDescriptor;
using testing::SeededInfo;
using testing::TempDir;

constexpr int kV = 16, kK = 8, kWords = 3, kThreads = 4;

// Starts the helper with its stdout on a pipe; returns its pid and the pipe's read end.
pid_t StartHelper(const std::string& directory, int* out_fd) {
  int fds[2];
  if (::pipe(fds) != 0) return -1;
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // never outlive a test that died
    ::dup2(fds[1], STDOUT_FILENO);
    ::close(fds[0]);
    ::close(fds[1]);
    const std::string threads = std::to_string(kThreads), V = std::to_string(kV), K = std::to_string(kK),
                      words = std::to_string(kWords);
    ::execl(VPR_JOURNAL_CRASH_HELPER, VPR_JOURNAL_CRASH_HELPER, directory.c_str(), "--threads", threads.c_str(),
            "--V", V.c_str(), "--K", K.c_str(), "--words", words.c_str(), "--checkpoint-every", "64",
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(fds[1]);
  *out_fd = fds[0];
  return pid;
}

TEST(JournalCrash, EveryAcknowledgedIdSurvivesKillMinus9) {
  TempDir dir;
  int fd = -1;
  const pid_t pid = StartHelper(dir.path(), &fd);
  ASSERT_GT(pid, 0);
  std::string text;
  bool killed = false;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  // Read until EOF: after the kill, what the helper already wrote is still in the pipe.
  for (;;) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 1000) == 0) {
      if (std::chrono::steady_clock::now() < deadline) continue;
      ::kill(pid, SIGKILL);
      ::waitpid(pid, nullptr, 0);
      FAIL() << "the helper printed no more after " << text.size() << " bytes within 30 s";
    }
    char buffer[4096];
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n <= 0) break;
    text.append(buffer, static_cast<size_t>(n));
    if (!killed && std::count(text.begin(), text.end(), '\n') >= 200) {
      ASSERT_EQ(::kill(pid, SIGKILL), 0);
      killed = true;
    }
  }
  ::close(fd);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(killed) << "the helper ended by itself (status " << status << "): " << text;
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);

  // Complete lines only: a line cut by the kill was never fully printed.
  std::map<ReferenceId, uint64_t> acknowledged;
  std::istringstream lines(text.substr(0, text.rfind('\n') + 1));
  std::string ack;
  ReferenceId id = 0;
  uint64_t seed = 0;
  while (lines >> ack >> id >> seed) {
    ASSERT_EQ(ack, "ACK");
    ASSERT_TRUE(acknowledged.emplace(id, seed).second) << "id " << id << " acknowledged twice";
  }
  ASSERT_GE(acknowledged.size(), 200u);

  DurableDatabaseOptions o;
  o.directory = dir.path();
  o.database.vocabulary_id = "vocab-crash";
  o.database.V = kV;
  o.database.K = kK;
  o.database.threads = 1;
  o.background_checkpoints = false;
  o.log = [](const std::string&) {};
  DurableDatabase db(o);
  // What the kill left (a torn record, a stale journal from a checkpoint cut short), for the log.
  for (const std::string& m : db.recovery().messages) std::cout << "recovery: " << m << "\n";
  std::cout << acknowledged.size() << " acknowledged, " << db.database().size() << " present, snapshot "
            << (db.recovery().snapshot_loaded ? "loaded" : "absent") << ", " << db.recovery().replay.records
            << " journal records replayed\n";
  for (const auto& [ack_id, ack_seed] : acknowledged)
    EXPECT_TRUE(SameReference(db.database(), ack_id, SeededInfo(ack_seed), SeededDescriptor(ack_seed, kV, kK, kWords)));
  // Beyond those, at most one per thread: added, but killed before it printed.
  EXPECT_LE(db.database().size(), acknowledged.size() + kThreads);
  const std::vector<ReferenceId> ids = db.database().Ids();
  ASSERT_FALSE(ids.empty());
  const ReferenceId next = db.Add(SeededInfo(1), SeededDescriptor(1, kV, kK, kWords));
  EXPECT_GT(next, ids.back());  // above every id the killed process handed out
}

}  // namespace
}  // namespace vpr
