// The real vpr-matcher and its journal: damage in the middle refuses the start (the journal left
// byte for byte) and --salvage keeps every intact record; a second matcher on the same --database is
// refused naming the first; a full disk refuses only the enrolments it hits; a FIFO or a device given
// as --database or --vocab is refused at once.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>

#include "db/database_file.h"
#include "io/byte_io.h"
#include "matcher_fixture.h"
#include "testing/small_filesystem.h"

namespace vpr::matcher_testing {
namespace {

class MatcherJournalTest : public MatcherFixture {
 protected:
  std::string db_path() const { return dir_.File("refs.vprdb"); }
  std::string journal_path() const { return db_path() + ".journal"; }

  // Starts a matcher that must exit at once; returns its exit code and log.
  std::pair<int, std::string> StartAndExit(const std::vector<std::string>& args, const std::string& log) {
    ChildProcess& m = StartMatcher(args, log);
    const std::optional<int> code = m.WaitExit(kTimeout);
    EXPECT_TRUE(code.has_value()) << "vpr-matcher kept running: " << m.Output();
    return {code.value_or(-1), m.Output()};
  }
};

uint32_t U32At(const std::vector<uint8_t>& b, size_t at) {
  return static_cast<uint32_t>(b[at]) | static_cast<uint32_t>(b[at + 1]) << 8 | static_cast<uint32_t>(b[at + 2]) << 16 |
         static_cast<uint32_t>(b[at + 3]) << 24;
}

// Record boundaries of a journal, walked by hand from docs/formats.md: the header (magic 8, version
// 4, vocabulary id string, V 4, K 4, base next id 8, crc 4), then records of 9 framing bytes (crc,
// length, type) + length payload bytes.
std::vector<size_t> RecordStarts(const std::vector<uint8_t>& j) {
  size_t at = 8 + 4 + 4 + U32At(j, 12) + 4 + 4 + 8 + 4;
  std::vector<size_t> starts;
  while (at + 9 <= j.size()) {
    starts.push_back(at);
    at += 9 + U32At(j, at + 4);
  }
  EXPECT_EQ(at, j.size()) << "the journal does not end at a record boundary";
  return starts;
}

TEST_F(MatcherJournalTest, DamageInTheMiddleRefusesTheStartAndSalvageKeepsEveryIntactRecord) {
  StartMatcher({"--database", db_path()});
  std::mt19937 rng(41);
  std::map<ReferenceId, VladDescriptor> enrolled;
  {
    auto c = Connect();
    for (int i = 0; i < 40; ++i) {
      const VladDescriptor d = RandomDescriptor(vocabulary_.V, vocabulary_.K, 6, rng);
      enrolled[c->Enrol(d, "cam", i, 0, "m" + std::to_string(i), kTimeout)] = d;
    }
  }
  // A crash: no snapshot, everything is in the journal.
  ASSERT_EQ(matcher_->Kill(), 128 + SIGKILL);
  CleanSharedMemoryOfTheDead();
  std::vector<uint8_t> journal = ReadFileBytes(journal_path());
  const std::vector<size_t> starts = RecordStarts(journal);
  ASSERT_EQ(starts.size(), 40u);
  // A flipped byte at half the journal's length, inside record k (id k + 1: ids from 1 in order).
  const size_t flip = journal.size() / 2;
  const size_t k = static_cast<size_t>(std::upper_bound(starts.begin(), starts.end(), flip) - starts.begin()) - 1;
  ASSERT_GT(flip, starts[k] + 9) << "the flip should hit a payload";
  journal[flip] ^= 0x20;
  WriteFileAtomically(journal_path(), journal);

  const auto [refused, log] = StartAndExit({"--database", db_path()}, "refused.log");
  EXPECT_EQ(refused, 1) << log;
  EXPECT_NE(log.find("journal '" + journal_path() + "': damaged record at byte " + std::to_string(starts[k])),
            std::string::npos)
      << log;
  EXPECT_NE(log.find(std::to_string(40 - k - 1) + " valid records follow it"), std::string::npos) << log;
  EXPECT_NE(log.find("--salvage"), std::string::npos) << log;
  EXPECT_EQ(log.find("ready"), std::string::npos) << log;
  EXPECT_EQ(ReadFileBytes(journal_path()), journal) << "the refused journal was modified";
  EXPECT_FALSE(std::filesystem::exists(db_path())) << "a snapshot was written";

  StartMatcher({"--database", db_path(), "--salvage"}, "salvage.log");
  auto c = Connect();
  EXPECT_EQ(c->LatestStatus(kTimeout).database_size(), 39u);
  const std::string salvage_log = matcher_->Output();
  EXPECT_NE(salvage_log.find("salvaged: kept 39 valid records, lost 1 record"), std::string::npos) << salvage_log;
  const size_t kept_as = salvage_log.find("the damaged journal is kept as '");
  ASSERT_NE(kept_as, std::string::npos) << salvage_log;
  const size_t name_at = kept_as + std::string("the damaged journal is kept as '").size();
  const std::string copy = salvage_log.substr(name_at, salvage_log.find('\'', name_at) - name_at);
  EXPECT_EQ(ReadFileBytes(copy), journal) << "the damaged journal was not kept byte for byte";
  // Every enrolment but the damaged record's is there, bit for bit.
  c->Command("save", kTimeout);
  const std::unique_ptr<ReferenceDatabase> db = ReadDatabase(db_path(), vocabulary_.id, 1);
  EXPECT_EQ(db->size(), 39u);
  for (const auto& [id, d] : enrolled) {
    VladDescriptor got;
    if (id == k + 1) {
      EXPECT_FALSE(db->GetDescriptor(id, &got)) << "the damaged record came back";
      continue;
    }
    ASSERT_TRUE(db->GetDescriptor(id, &got)) << "intact reference " << id << " lost";
    EXPECT_EQ(got.values, d.values);
  }
  // Ids go on above any the lost record could have held.
  EXPECT_GT(c->Enrol(enrolled.begin()->second, "cam", 99, 0, "", kTimeout), 41u);
  c.reset();
  EXPECT_EQ(matcher_->Terminate(), 0) << matcher_->Output();
}

TEST_F(MatcherJournalTest, ASecondMatcherOnTheSameDatabaseIsRefusedNamingTheFirst) {
  ChildProcess& first = StartMatcher({"--database", db_path()});
  auto c = Connect();
  std::mt19937 rng(42);
  const VladDescriptor d = RandomDescriptor(vocabulary_.V, vocabulary_.K, 6, rng);
  EXPECT_EQ(c->Enrol(d, "cam", 1, 0, "", kTimeout), 1u);
  const std::vector<uint8_t> journal = ReadFileBytes(journal_path());

  // On another domain, so that only the database is shared.
  ChildProcess second(VPR_MATCHER_EXE,
                      {"--vocab", vocabulary_.path, "--domain", std::to_string(TestDomain()), "--database", db_path()},
                      dir_.File("second.log"));
  ASSERT_EQ(second.WaitExit(kTimeout), std::optional<int>(1)) << second.Output();
  char host[256] = {};
  ::gethostname(host, sizeof host - 1);
  const std::string log = second.Output();
  EXPECT_NE(log.find("database '" + db_path() + "' is in use by another process (pid " +
                     std::to_string(first.pid()) + " host " + host + " since "),
            std::string::npos)
      << log;
  EXPECT_NE(log.find("lock file '" + db_path() + ".lock'"), std::string::npos) << log;
  EXPECT_EQ(ReadFileBytes(journal_path()), journal) << "the refused matcher touched the journal";
  // The first goes on serving.
  EXPECT_EQ(c->Enrol(d, "cam", 2, 0, "", kTimeout), 2u);
  c.reset();
  // A killed holder leaves no lock behind: the kernel drops it with the process.
  ASSERT_EQ(first.Kill(), 128 + SIGKILL);
  CleanSharedMemoryOfTheDead();
  StartMatcher({"--database", db_path()}, "after.log");
  EXPECT_EQ(Connect()->LatestStatus(kTimeout).database_size(), 2u);
  EXPECT_EQ(matcher_->Terminate(), 0) << matcher_->Output();
}

// The real matcher on a 1 MiB filesystem that fills up: the enrolments it cannot journal are
// answered with the error, spend no id and are not kept; once there is space again enrolments go on
// (no save, no restart), and a restart holds exactly what was acknowledged.
TEST_F(MatcherJournalTest, AFullDiskRefusesOnlyTheEnrolmentsItHits) {
  vpr::testing::SmallFilesystem disk(dir_.File("disk"), 1 << 20);
  if (!disk.available()) GTEST_SKIP() << "no small filesystem to fill: " << disk.why();
  const std::string db = dir_.File("disk/refs.vprdb");
  StartMatcher({"--database", db});
  std::mt19937 rng(43);
  std::map<ReferenceId, VladDescriptor> acknowledged;
  auto c = Connect();
  for (int i = 0; i < 5; ++i) {
    const VladDescriptor d = RandomDescriptor(vocabulary_.V, vocabulary_.K, 6, rng);
    acknowledged[c->Enrol(d, "cam", i, 0, "", kTimeout)] = d;
  }
  disk.Fill();
  int refused = 0;
  for (int i = 5; refused < 3 && i < 1000; ++i) {
    const VladDescriptor d = RandomDescriptor(vocabulary_.V, vocabulary_.K, 6, rng);
    const vpr_msgs::msg::Answer a = c->WaitAnswer(c->SendEnrol(d, {"cam", i, 0, ""}, kTimeout), kTimeout);
    if (a.kind() == vpr_msgs::msg::ANSWER_ENROLLED) {
      acknowledged[a.reference_id()] = d;  // the journal's last page still had room
      continue;
    }
    ASSERT_EQ(a.kind(), vpr_msgs::msg::ANSWER_ERROR);
    EXPECT_NE(a.error().find("No space left on device"), std::string::npos) << a.error();
    EXPECT_NE(a.error().find("not stored"), std::string::npos) << a.error();
    ++refused;
  }
  ASSERT_EQ(refused, 3) << "the disk never filled";
  disk.Free();
  const VladDescriptor d = RandomDescriptor(vocabulary_.V, vocabulary_.K, 6, rng);
  const ReferenceId next = c->Enrol(d, "cam", 2000, 0, "", kTimeout);
  EXPECT_EQ(next, acknowledged.rbegin()->first + 1) << "a refused enrolment spent an id";
  acknowledged[next] = d;
  c.reset();
  EXPECT_EQ(matcher_->Terminate(), 0) << matcher_->Output();
  const std::unique_ptr<ReferenceDatabase> saved = ReadDatabase(db, vocabulary_.id, 1);
  EXPECT_EQ(saved->size(), acknowledged.size());
  for (const auto& [id, descriptor] : acknowledged) {
    VladDescriptor got;
    ASSERT_TRUE(saved->GetDescriptor(id, &got)) << "acknowledged reference " << id << " missing";
    EXPECT_EQ(got.values, descriptor.values);
  }
  CleanSharedMemoryOfTheDead();
}

TEST_F(MatcherJournalTest, AFifoOrADeviceIsRefusedAtOnce) {
  const std::string fifo = dir_.File("fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const auto [database_code, database_log] = StartAndExit({"--database", fifo}, "database.log");
  EXPECT_EQ(database_code, 1);
  EXPECT_NE(database_log.find("--database '" + fifo + "' is a FIFO (named pipe), not a regular file"),
            std::string::npos)
      << database_log;
  // --vocab is checked while the command line is parsed (util/flag_checks.h): a usage error, exit 2.
  for (const std::string& vocab : {fifo, std::string("/dev/zero")}) {
    ChildProcess m(VPR_MATCHER_EXE, {"--vocab", vocab, "--domain", std::to_string(domain_)}, dir_.File("vocab.log"));
    ASSERT_EQ(m.WaitExit(kTimeout), std::optional<int>(2)) << m.Output();
    EXPECT_NE(m.Output().find("--vocab: '" + vocab + "' is not a file"), std::string::npos) << m.Output();
  }
}

}  // namespace
}  // namespace vpr::matcher_testing
