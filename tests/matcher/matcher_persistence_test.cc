// The matcher's database file: saved on command and at a clean shutdown, loaded at restart (the
// same answers, ids never reused), and a damaged or foreign file refused at start, left untouched.
#include <gtest/gtest.h>

#include <filesystem>

#include "db/database_file.h"
#include "io/byte_io.h"
#include "matcher_fixture.h"

namespace vpr::matcher_testing {
namespace {

class MatcherPersistenceTest : public MatcherFixture {
 protected:
  std::string db_path() const { return dir_.File("refs.vprdb"); }
};

TEST_F(MatcherPersistenceTest, RestartFromTheSavedDatabaseAnswersTheSame) {
  StartMatcher({"--database", db_path()});
  std::mt19937 rng(21);
  std::map<ReferenceId, VladDescriptor> references;
  std::vector<VladDescriptor> queries;
  std::vector<client::QueryAnswer> before;
  client::QueryOptions k4;
  k4.k = 4;
  {
    auto c = Connect();
    for (int i = 0; i < 25; ++i) {
      const VladDescriptor d = RandomDescriptor(vocabulary_.V, vocabulary_.K, 6, rng);
      references[c->Enrol(d, i % 2 ? "odd" : "even", i, 1000 + i, "meta" + std::to_string(i), kTimeout)] = d;
    }
    c->Command("save", kTimeout);
    ASSERT_TRUE(std::filesystem::exists(db_path())) << "save answered DONE but wrote no file";
    EXPECT_EQ(ReadDatabase(db_path(), vocabulary_.id, 1)->size(), 25u);
    for (int i = 0; i < 6; ++i) {
      queries.push_back(Perturbed(references.at(1 + 4 * i), 0.05f, rng));
      before.push_back(c->Query(queries.back(), k4, kTimeout));
    }
  }
  EXPECT_EQ(matcher_->Terminate(), 0) << MatcherLog();

  StartMatcher({"--database", db_path()}, "restart.log");
  auto c = Connect();
  // A status is published only once the start-up lines are written.
  EXPECT_EQ(c->LatestStatus(kTimeout).database_size(), 25u);
  EXPECT_NE(matcher_->Output().find("25 references loaded from " + db_path()), std::string::npos) << matcher_->Output();
  for (size_t i = 0; i < queries.size(); ++i) {
    const client::QueryAnswer after = c->Query(queries[i], k4, kTimeout);
    ASSERT_EQ(after.matches.size(), before[i].matches.size());
    for (size_t r = 0; r < after.matches.size(); ++r) {
      EXPECT_EQ(after.matches[r].reference_id, before[i].matches[r].reference_id);
      EXPECT_NEAR(after.matches[r].score, before[i].matches[r].score, 1e-5);
      EXPECT_EQ(after.matches[r].source, before[i].matches[r].source);
      EXPECT_EQ(after.matches[r].frame, before[i].matches[r].frame);
      EXPECT_EQ(after.matches[r].metadata, before[i].matches[r].metadata);
    }
    // And both agree with the offline scores.
    const std::vector<ExpectedMatch> expected = ExpectedTopK(queries[i], references, 4);
    ASSERT_EQ(after.matches.size(), expected.size());
    for (size_t r = 0; r < expected.size(); ++r) EXPECT_EQ(after.matches[r].reference_id, expected[r].id);
    EXPECT_EQ(after.database_size, 25u);
  }
  // Ids continue after the loaded ones.
  EXPECT_EQ(c->Enrol(RandomDescriptor(vocabulary_.V, vocabulary_.K, 6, rng), "new", 0, 0, "", kTimeout), 26u);
}

TEST_F(MatcherPersistenceTest, CleanShutdownSavesTheDatabase) {
  StartMatcher({"--database", db_path()});
  std::mt19937 rng(22);
  std::map<ReferenceId, VladDescriptor> references;
  {
    auto c = Connect();
    for (int i = 0; i < 10; ++i) {
      const VladDescriptor d = RandomDescriptor(vocabulary_.V, vocabulary_.K, 6, rng);
      references[c->Enrol(d, "cam", 100 + i, 5000000000LL * i + 7, "m" + std::to_string(i), kTimeout)] = d;
    }
  }
  EXPECT_FALSE(std::filesystem::exists(db_path())) << "saved before being asked to";
  EXPECT_EQ(matcher_->Terminate(), 0) << MatcherLog();
  EXPECT_NE(MatcherLog().find("saved 10 references to " + db_path()), std::string::npos) << MatcherLog();

  const std::unique_ptr<ReferenceDatabase> db = ReadDatabase(db_path(), vocabulary_.id, 1);
  ASSERT_EQ(db->size(), 10u);
  for (const auto& [id, d] : references) {
    ReferenceInfo info;
    ASSERT_TRUE(db->GetInfo(id, &info));
    const int i = static_cast<int>(id) - 1;
    EXPECT_EQ(info.source, "cam");
    EXPECT_EQ(info.frame, 100 + i);
    EXPECT_EQ(info.stamp_ns, 5000000000LL * i + 7);
    EXPECT_EQ(info.metadata, "m" + std::to_string(i));
    VladDescriptor stored;
    ASSERT_TRUE(db->GetDescriptor(id, &stored));
    EXPECT_EQ(stored.words, d.words);
    EXPECT_EQ(stored.values, d.values);
  }
}

// Writes a valid snapshot of 3 references for `vocabulary_id` to `path`.
void WriteSnapshot(const std::string& path, const std::string& vocabulary_id) {
  DatabaseOptions o;
  o.vocabulary_id = vocabulary_id;
  o.V = 32;
  o.K = 8;
  o.threads = 1;
  std::unique_ptr<ReferenceDatabase> db = CreateDatabase(o);
  std::mt19937 rng(23);
  for (int i = 0; i < 3; ++i) {
    ReferenceInfo info;
    info.source = "cam";
    info.frame = i;
    db->Add(info, RandomDescriptor(32, 8, 5, rng));
  }
  WriteDatabase(path, *db);
}

struct Damage {
  std::string name;
  std::function<void(std::vector<uint8_t>&)> apply;
  std::string message_part;
  friend void PrintTo(const Damage& d, std::ostream* os) { *os << d.name; }
};

class MatcherDamagedDatabaseTest : public MatcherPersistenceTest, public ::testing::WithParamInterface<Damage> {};

TEST_P(MatcherDamagedDatabaseTest, IsRefusedAtStartAndLeftUntouched) {
  WriteSnapshot(db_path(), vocabulary_.id);
  std::vector<uint8_t> bytes = ReadFileBytes(db_path());
  GetParam().apply(bytes);
  WriteFileAtomically(db_path(), bytes);

  ChildProcess& m = StartMatcher({"--database", db_path()});
  const std::optional<int> code = m.WaitExit(kTimeout);
  ASSERT_TRUE(code.has_value()) << "vpr-matcher kept running on a damaged database";
  EXPECT_EQ(*code, 1);
  const std::string log = m.Output();
  EXPECT_NE(log.find(db_path()), std::string::npos) << log;
  EXPECT_NE(log.find(GetParam().message_part), std::string::npos) << log;
  EXPECT_EQ(log.find("ready"), std::string::npos) << "started serving: " << log;
  EXPECT_EQ(ReadFileBytes(db_path()), bytes) << "the refused file was modified";
}

INSTANTIATE_TEST_SUITE_P(
    Damages, MatcherDamagedDatabaseTest,
    ::testing::Values(Damage{"flipped_byte", [](std::vector<uint8_t>& b) { b[b.size() / 2] ^= 0x40; }, "checksum"},
                      Damage{"truncated", [](std::vector<uint8_t>& b) { b.resize(b.size() - 9); }, "truncated"},
                      Damage{"bad_magic", [](std::vector<uint8_t>& b) { b[0] = 'X'; }, "magic"},
                      Damage{"empty", [](std::vector<uint8_t>& b) { b.clear(); }, "empty"}),
    [](const ::testing::TestParamInfo<Damage>& p) { return p.param.name; });

TEST_F(MatcherPersistenceTest, RefusesTheDatabaseOfAnotherVocabulary) {
  WriteSnapshot(db_path(), "0badc0de");
  const std::vector<uint8_t> bytes = ReadFileBytes(db_path());
  ChildProcess& m = StartMatcher({"--database", db_path()});
  const std::optional<int> code = m.WaitExit(kTimeout);
  ASSERT_TRUE(code.has_value()) << "vpr-matcher kept running on a foreign database";
  EXPECT_EQ(*code, 1);
  const std::string log = m.Output();
  EXPECT_NE(log.find("0badc0de"), std::string::npos) << log;
  EXPECT_NE(log.find(vocabulary_.id), std::string::npos) << log;
  EXPECT_EQ(ReadFileBytes(db_path()), bytes);
}

TEST_F(MatcherPersistenceTest, RefusesBadUsage) {
  ChildProcess& m = StartMatcher({"--top-k", "0"});
  ASSERT_EQ(m.WaitExit(kTimeout), std::optional<int>(2));
  EXPECT_NE(m.Output().find("--top-k: 0 is outside 1..1000"), std::string::npos) << m.Output();
  ChildProcess shard(VPR_MATCHER_EXE, {"--vocab", vocabulary_.path, "--shards", "3", "--shard-index", "3"},
                     dir_.File("shard.log"));
  ASSERT_EQ(shard.WaitExit(kTimeout), std::optional<int>(2));
  EXPECT_NE(shard.Output().find("--shard-index must be in [0, --shards) = [0, 3), got 3"), std::string::npos)
      << shard.Output();
  ChildProcess missing(VPR_MATCHER_EXE, {"--domain", "3"}, dir_.File("missing.log"));
  ASSERT_EQ(missing.WaitExit(kTimeout), std::optional<int>(2));
  EXPECT_NE(missing.Output().find("--vocab"), std::string::npos) << missing.Output();
}

TEST_F(MatcherPersistenceTest, NamesTheDdsProfileItCannotUse) {
  ChildProcess& m = StartMatcher({"--dds-profile", "no_such_profile"});
  ASSERT_EQ(m.WaitExit(kTimeout), std::optional<int>(1));
  EXPECT_NE(m.Output().find("DDS participant profile 'no_such_profile' not found"), std::string::npos) << m.Output();
}

}  // namespace
}  // namespace vpr::matcher_testing
