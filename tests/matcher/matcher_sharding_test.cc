// Three vpr-matcher shards (--shards 3 --shard-index I) behave as one matcher: every enrolment lands
// on exactly the shard the rule names (checked with a CRC-32 computed in the test), the merged
// answers equal those of one unsharded matcher holding everything, a killed shard gives partial
// answers within the deadline, and a shard refuses another shard's database file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "db/database_file.h"
#include "io/byte_io.h"
#include "io/descriptor_file.h"
#include "matcher_fixture.h"

#ifndef VPR_CLI_EXE
#error "VPR_CLI_EXE (the path of vpr) must be defined by the build"
#endif

namespace vpr::matcher_testing {
namespace {

constexpr uint32_t kShards = 3;

struct Reference {
  std::string source;
  int64_t frame = 0;
  VladDescriptor descriptor;
  uint32_t owner = 0;  // by the rule, computed here
};

class MatcherShardingTest : public MatcherFixture {
 protected:
  std::string ShardDb(uint32_t i) const { return dir_.File("shard-" + std::to_string(i) + ".vprdb"); }

  // Shard `index` of kShards on the test's domain, with a database file of its own (or `database`).
  ChildProcess& StartShard(uint32_t index, const std::string& database = "", uint32_t shards = kShards,
                           const std::string& log = "") {
    const std::string i = std::to_string(index);
    std::vector<std::string> args{"--vocab",  vocabulary_.path, "--domain", std::to_string(domain_), "--id",
                                  "shard-" + i, "--status-period-ms", "100", "--shards", std::to_string(shards),
                                  "--shard-index", i, "--database", database.empty() ? ShardDb(index) : database};
    auto p = std::make_unique<ChildProcess>(VPR_MATCHER_EXE, args,
                                            dir_.File(log.empty() ? "shard-" + i + ".log" : log));
    processes_.push_back(std::move(p));
    return *processes_.back();
  }
  void StartAllShards() {
    for (uint32_t i = 0; i < kShards; ++i) shard_[i] = &StartShard(i);
  }

  std::unique_ptr<client::MatcherClient> ConnectTo(int domain) {
    client::ClientOptions o = ClientOptions();
    o.dds.domain = domain;
    auto c = std::make_unique<client::MatcherClient>(o);
    EXPECT_TRUE(c->WaitForMatcher(kTimeout)) << "the handshake did not complete on domain " << domain << "\n"
                                             << Logs();
    return c;
  }

  std::string Logs() const {
    std::string all;
    for (const auto& p : processes_) all += p->Output() + "\n";
    return all + MatcherLog();
  }

  // `n` references of two sources, their owners by the rule.
  std::vector<Reference> MakeReferences(int n, std::mt19937& rng) const {
    std::vector<Reference> refs;
    for (int i = 0; i < n; ++i) {
      Reference r;
      r.source = i % 2 ? "left" : "right";
      r.frame = i / 2;
      r.descriptor = RandomDescriptor(vocabulary_.V, vocabulary_.K, 6, rng);
      r.owner = ExpectedShard(r.source, r.frame, kShards);
      refs.push_back(std::move(r));
    }
    return refs;
  }

  // Enrols all of `refs` through `c` (streamed), returns the id each got.
  std::vector<ReferenceId> EnrolAll(client::MatcherClient& c, const std::vector<Reference>& refs) {
    std::vector<uint64_t> sequence;
    for (const Reference& r : refs)
      sequence.push_back(c.SendEnrol(r.descriptor, {r.source, r.frame, 0, r.source + "/" + std::to_string(r.frame)},
                                     kTimeout));
    std::vector<ReferenceId> ids;
    for (uint64_t s : sequence) ids.push_back(c.WaitEnrolled(s, kTimeout));
    return ids;
  }

  std::vector<std::unique_ptr<ChildProcess>> processes_;
  ChildProcess* shard_[kShards] = {};
};

std::map<uint32_t, size_t> CountByOwner(const std::vector<Reference>& refs) {
  std::map<uint32_t, size_t> n;
  for (uint32_t s = 0; s < kShards; ++s) n[s] = 0;
  for (const Reference& r : refs) ++n[r.owner];
  return n;
}

TEST_F(MatcherShardingTest, ThreeShardsAnswerExactlyAsOneMatcher) {
  StartAllShards();
  const int single_domain = TestDomain();
  {
    std::vector<std::string> args{"--vocab", vocabulary_.path, "--domain", std::to_string(single_domain), "--id",
                                  "single", "--status-period-ms", "100", "--decide-on", "reranked"};  // as the shards
    processes_.push_back(std::make_unique<ChildProcess>(VPR_MATCHER_EXE, args, dir_.File("single.log")));
  }
  auto sharded = ConnectTo(domain_);
  auto single = ConnectTo(single_domain);
  EXPECT_EQ(sharded->shards_ready().shard_count, kShards);
  EXPECT_EQ(single->shards_ready().shard_count, 1u);

  std::mt19937 rng(41);
  const std::vector<Reference> refs = MakeReferences(300, rng);
  const std::vector<ReferenceId> sharded_ids = EnrolAll(*sharded, refs);
  const std::vector<ReferenceId> single_ids = EnrolAll(*single, refs);

  // Each reference landed on its owner: global id = local id * 3 + shard index, all distinct.
  std::set<ReferenceId> distinct(sharded_ids.begin(), sharded_ids.end());
  EXPECT_EQ(distinct.size(), refs.size());
  std::map<ReferenceId, VladDescriptor> single_refs;
  for (size_t i = 0; i < refs.size(); ++i) {
    EXPECT_EQ(sharded_ids[i] % kShards, refs[i].owner) << refs[i].source << " frame " << refs[i].frame;
    EXPECT_EQ(single_ids[i], i + 1);
    single_refs[single_ids[i]] = refs[i].descriptor;
  }
  const std::map<uint32_t, size_t> owned = CountByOwner(refs);
  for (const auto& [shard, n] : owned) EXPECT_GT(n, 60u) << "shard " << shard << ": the rule spreads unevenly";

  // 50 queries: near 40 references, 10 places never enrolled; k 5, the default (10), a source filter.
  for (int q = 0; q < 50; ++q) {
    const VladDescriptor query = q < 40 ? Perturbed(refs[(q * 37) % refs.size()].descriptor, 0.05f, rng)
                                        : RandomDescriptor(vocabulary_.V, vocabulary_.K, 6, rng);
    client::QueryOptions o;
    o.k = q % 10 == 9 ? 0 : 5;
    if (q % 7 == 3) o.include_sources = {"left"};
    const client::QueryAnswer merged = sharded->Query(query, o, kTimeout);
    const client::QueryAnswer one = single->Query(query, o, kTimeout);
    SCOPED_TRACE("query " + std::to_string(q));
    EXPECT_FALSE(merged.partial) << merged.error;
    EXPECT_EQ(merged.shards_answered, (std::vector<uint32_t>{0, 1, 2}));
    EXPECT_EQ(merged.database_size, 300u);
    EXPECT_EQ(merged.matcher_id, "shard-0,shard-1,shard-2");
    ASSERT_EQ(one.matches.size(), o.k == 0 ? 10u : 5u);
    ASSERT_EQ(merged.matches.size(), one.matches.size());
    for (size_t r = 0; r < one.matches.size(); ++r) {
      EXPECT_EQ(merged.matches[r].source, one.matches[r].source) << "rank " << r;
      EXPECT_EQ(merged.matches[r].frame, one.matches[r].frame) << "rank " << r;
      EXPECT_NEAR(merged.matches[r].score, one.matches[r].score, 1e-6) << "rank " << r;
      EXPECT_EQ(merged.matches[r].metadata, one.matches[r].metadata);
    }
    EXPECT_EQ(merged.known_place, one.known_place);
    // And the single matcher agrees with the scores computed offline.
    const auto expected = ExpectedTopK(query, single_refs, o.k == 0 ? 10 : o.k, [&](ReferenceId id) {
      return o.include_sources.empty() || refs[id - 1].source == "left";
    });
    for (size_t r = 0; r < expected.size(); ++r) EXPECT_EQ(one.matches[r].reference_id, expected[r].id);
  }

  // Statuses: each shard holds exactly its share and ignored the rest.
  const auto statuses = sharded->WaitForStatuses(
      [&](const std::vector<vpr_msgs::msg::MatcherStatus>& all) {
        if (all.size() != kShards) return false;
        for (const auto& s : all)
          if (s.shard_count() != kShards || s.database_size() != owned.at(s.shard_index()) ||
              s.not_mine() != refs.size() - owned.at(s.shard_index()) || s.queries() != 50)
            return false;
        return true;
      },
      kTimeout);
  uint64_t total = 0;
  for (const auto& s : statuses) {
    EXPECT_EQ(s.matcher_id(), "shard-" + std::to_string(s.shard_index()));
    EXPECT_EQ(s.enrolments(), owned.at(s.shard_index()));
    EXPECT_EQ(s.queries(), 50u);
    EXPECT_EQ(s.rejected(), 0u);
    total += s.database_size();
  }
  EXPECT_EQ(total, refs.size());
  // `vpr status`: one line per shard (with the participant each status came from), and the total.
  ChildProcess vpr_status(VPR_CLI_EXE, {"status", "--domain", std::to_string(domain_), "--timeout-ms", "15000"},
                          dir_.File("vpr_status.log"));
  ASSERT_EQ(vpr_status.WaitExit(kTimeout * 2), std::optional<int>(0)) << vpr_status.Output();
  const std::string status = vpr_status.Output();
  for (uint32_t i = 0; i < kShards; ++i) {
    const std::string head = "matcher shard-" + std::to_string(i) + " shard " + std::to_string(i) + " of 3 participant ";
    const std::string line = ": vocabulary " + vocabulary_.id + " (V=32, K=8), database_size " +
                             std::to_string(owned.at(i)) + ", queries 50, enrolments " + std::to_string(owned.at(i)) +
                             ", duplicates 0, not_mine " + std::to_string(refs.size() - owned.at(i)) +
                             ", rejected 0, refused_samples 0, ";
    const size_t at = status.find(head);
    ASSERT_NE(at, std::string::npos) << "no '" << head << "' in\n" << status;
    EXPECT_EQ(status.find(line, at), status.find(':', at + head.size())) << "no '" << line << "' after '" << head
                                                                          << "' in\n" << status;
  }
  EXPECT_NE(status.find("total: 300 references in 3 of 3 shards\n"), std::string::npos) << status;
  EXPECT_EQ(status.find("missing"), std::string::npos) << status;
  EXPECT_EQ(status.find("warning"), std::string::npos) << status;

  // Every shard saves its own file, holding only its references.
  sharded->Command("save", kTimeout);
  size_t in_files = 0;
  for (uint32_t i = 0; i < kShards; ++i) {
    const std::unique_ptr<ReferenceDatabase> db = ReadDatabase(ShardDb(i), vocabulary_.id, 1);
    EXPECT_EQ(db->size(), owned.at(i));
    db->VisitAll([&](const ReferenceInfo& info, const VladDescriptor&) {
      EXPECT_EQ(ExpectedShard(info.source, info.frame, kShards), i) << info.source << " " << info.frame;
    });
    in_files += db->size();
    const std::vector<uint8_t> record = ReadFileBytes(ShardDb(i) + ".shard");
    const std::string text(record.begin(), record.end());
    EXPECT_NE(text.find("shard_index " + std::to_string(i) + "\nshard_count 3\n"), std::string::npos) << text;
  }
  EXPECT_EQ(in_files, refs.size());

  // Removal: by id on the owner shard only, by source on every shard; still exactly one matcher.
  for (size_t i : {0u, 7u, 100u, 299u}) {
    EXPECT_TRUE(sharded->Remove(sharded_ids[i], kTimeout)) << i;
    EXPECT_TRUE(single->Remove(single_ids[i], kTimeout)) << i;
    EXPECT_FALSE(sharded->Remove(sharded_ids[i], kTimeout)) << i;
  }
  const size_t left_remaining = static_cast<size_t>(
      std::count_if(refs.begin(), refs.end(), [](const Reference& r) { return r.source == "left"; })) - 2;  // 7, 299
  EXPECT_EQ(sharded->RemoveSource("left", kTimeout), left_remaining);
  EXPECT_EQ(single->RemoveSource("left", kTimeout), left_remaining);
  for (int q = 0; q < 10; ++q) {
    const VladDescriptor query = Perturbed(refs[(q * 61) % refs.size()].descriptor, 0.05f, rng);
    const client::QueryAnswer merged = sharded->Query(query, {}, kTimeout);
    const client::QueryAnswer one = single->Query(query, {}, kTimeout);
    EXPECT_EQ(merged.database_size, 300u - 4 - left_remaining);
    EXPECT_EQ(one.database_size, merged.database_size);
    ASSERT_EQ(merged.matches.size(), one.matches.size());
    for (size_t r = 0; r < one.matches.size(); ++r) {
      EXPECT_EQ(merged.matches[r].source, "right");
      EXPECT_EQ(merged.matches[r].frame, one.matches[r].frame) << "rank " << r;
      EXPECT_NEAR(merged.matches[r].score, one.matches[r].score, 1e-6) << "rank " << r;
    }
  }
}

TEST_F(MatcherShardingTest, AKilledShardGivesAPartialAnswerWithinTheDeadline) {
  StartAllShards();
  auto c = ConnectTo(domain_);
  std::mt19937 rng(42);
  const std::vector<Reference> refs = MakeReferences(60, rng);
  const std::vector<ReferenceId> ids = EnrolAll(*c, refs);
  std::map<ReferenceId, VladDescriptor> live;  // what shards 0 and 1 hold
  for (size_t i = 0; i < refs.size(); ++i)
    if (refs[i].owner != 2) live[ids[i]] = refs[i].descriptor;

  ASSERT_EQ(shard_[2]->Kill(), 128 + SIGKILL);
  const VladDescriptor query = Perturbed(refs[3].descriptor, 0.05f, rng);
  client::QueryOptions o;
  o.k = 4;
  const auto start = std::chrono::steady_clock::now();
  const client::QueryAnswer a = c->Query(query, o, Millis(1500));
  const auto elapsed = std::chrono::steady_clock::now() - start;
  EXPECT_GE(elapsed, Millis(1500)) << "complete before the deadline without shard 2?";
  EXPECT_LT(elapsed, Millis(1500 + 3000)) << "no answer near the deadline";
  EXPECT_TRUE(a.partial);
  EXPECT_EQ(a.shard_count, kShards);
  EXPECT_EQ(a.shards_answered, (std::vector<uint32_t>{0, 1}));
  EXPECT_EQ(a.error, "shard 2 of 3 did not answer within 1500 ms");
  // The merge of the two live shards: the top 4 of their references, computed offline.
  const auto expected = ExpectedTopK(query, live, 4);
  ASSERT_EQ(a.matches.size(), expected.size());
  for (size_t r = 0; r < expected.size(); ++r) {
    EXPECT_EQ(a.matches[r].reference_id, expected[r].id) << "rank " << r;
    EXPECT_NEAR(a.matches[r].score, expected[r].score, 1e-5);
  }

  // The command line says so too: a new client's handshake gets 2 of the 3 shards.
  DescriptorSet set{vocabulary_.id, "global", vocabulary_.V, vocabulary_.K, {"q.jpg"}, {query}, "", {}};
  WriteDescriptorSet(dir_.File("q.vdesc"), set);
  const std::string d = std::to_string(domain_);
  // Generous: the new process must discover the live shards within it (seconds on a loaded machine).
  ChildProcess vpr_query(
      VPR_CLI_EXE,
      {"query", "--descriptors", dir_.File("q.vdesc"), "--top-k", "2", "--domain", d, "--timeout-ms", "2500"},
      dir_.File("vpr_query.log"));
  ASSERT_EQ(vpr_query.WaitExit(kTimeout), std::optional<int>(0)) << vpr_query.Output();
  const std::string out = vpr_query.Output();
  EXPECT_NE(out.find(" vpr warn: only shards 0,1 of 3 answered within 2500 ms; answers will be partial"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("q.jpg: partial: shards 0,1 of 3 answered (shard 2 of 3 did not answer within 2500 ms)"),
            std::string::npos)
      << out;
  char best[160];
  std::snprintf(best, sizeof best, "q.jpg: best reference %llu (", static_cast<unsigned long long>(expected[0].id));
  EXPECT_NE(out.find(best), std::string::npos) << out;

  c.reset();
  for (uint32_t i : {0u, 1u}) EXPECT_EQ(shard_[i]->Terminate(), 0) << Logs();
  CleanSharedMemoryOfTheDead();
}

TEST_F(MatcherShardingTest, RestartKeepsIdsAndRefusesAnotherShardsFile) {
  StartAllShards();
  std::mt19937 rng(43);
  const std::vector<Reference> refs = MakeReferences(30, rng);
  std::vector<ReferenceId> ids;
  {
    auto c = ConnectTo(domain_);
    ids = EnrolAll(*c, refs);
  }
  for (ChildProcess* s : shard_) EXPECT_EQ(s->Terminate(), 0) << Logs();  // clean stop: each saves its file

  // Shard 0's file under another identity: refused, named, left untouched.
  const std::vector<uint8_t> bytes = ReadFileBytes(ShardDb(0));
  struct Wrong {
    uint32_t index, count;
    std::string says;
  };
  for (const Wrong& w : {Wrong{1, 3, "this matcher is shard 1 of 3"}, Wrong{0, 2, "this matcher is shard 0 of 2"},
                         Wrong{0, 1, "this matcher is shard 0 of 1"}}) {
    ChildProcess& m = StartShard(w.index, ShardDb(0), w.count, "wrong-" + std::to_string(w.index) + "-" +
                                                                    std::to_string(w.count) + ".log");
    ASSERT_EQ(m.WaitExit(kTimeout), std::optional<int>(1)) << m.Output();
    EXPECT_NE(m.Output().find("database '" + ShardDb(0) + "' was saved by shard 0 of 3"), std::string::npos)
        << m.Output();
    EXPECT_NE(m.Output().find(w.says), std::string::npos) << m.Output();
    EXPECT_EQ(m.Output().find("ready"), std::string::npos) << m.Output();
  }
  EXPECT_EQ(ReadFileBytes(ShardDb(0)), bytes);

  // A file saved by an unsharded matcher (no shard record) is refused by a shard.
  {
    std::unique_ptr<ReferenceDatabase> db = CreateDatabase({vocabulary_.id, vocabulary_.V, vocabulary_.K, 1});
    ReferenceInfo info;
    info.source = "cam";
    db->Add(info, RandomDescriptor(vocabulary_.V, vocabulary_.K, 4, rng));
    WriteDatabase(dir_.File("unsharded.vprdb"), *db);
    ChildProcess& m = StartShard(0, dir_.File("unsharded.vprdb"), kShards, "unsharded.log");
    ASSERT_EQ(m.WaitExit(kTimeout), std::optional<int>(1)) << m.Output();
    EXPECT_NE(m.Output().find("has no shard record"), std::string::npos) << m.Output();
  }

  // Restarted from their files, the shards answer with the same global ids.
  StartAllShards();
  auto c = ConnectTo(domain_);
  std::map<ReferenceId, VladDescriptor> by_id;
  for (size_t i = 0; i < refs.size(); ++i) by_id[ids[i]] = refs[i].descriptor;
  const VladDescriptor query = Perturbed(refs[7].descriptor, 0.02f, rng);
  client::QueryOptions o;
  o.k = 3;
  const client::QueryAnswer a = c->Query(query, o, kTimeout);
  EXPECT_FALSE(a.partial) << a.error;
  const auto expected = ExpectedTopK(query, by_id, 3);
  ASSERT_EQ(a.matches.size(), 3u);
  EXPECT_EQ(a.matches[0].reference_id, ids[7]);
  for (size_t r = 0; r < 3; ++r) EXPECT_EQ(a.matches[r].reference_id, expected[r].id);
  // Local ids continue after the loaded ones, so the next global id of the owner is (n + 1) * 3 + owner.
  const std::map<uint32_t, size_t> owned = CountByOwner(refs);
  const Reference next{"left", 1000, RandomDescriptor(vocabulary_.V, vocabulary_.K, 6, rng),
                       ExpectedShard("left", 1000, kShards)};
  EXPECT_EQ(c->Enrol(next.descriptor, next.source, next.frame, 0, "", kTimeout),
            (owned.at(next.owner) + 1) * kShards + next.owner);
}

}  // namespace
}  // namespace vpr::matcher_testing
