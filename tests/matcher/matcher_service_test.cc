// The real vpr-matcher process over loopback DDS: enrolments and queries answered exactly as the
// offline scores say, asynchronous streams, two clients at once, and the status it publishes.
#include <gtest/gtest.h>

#include <thread>

#include "db/half_float.h"
#include "matcher_fixture.h"

namespace vpr::matcher_testing {
namespace {

class MatcherServiceTest : public MatcherFixture {
 protected:
  // Enrols `n` random references through `c`, recording their descriptors and fields.
  void EnrolRandom(client::MatcherClient& c, int n, const std::string& source, std::mt19937& rng) {
    for (int i = 0; i < n; ++i) {
      const VladDescriptor d = RandomDescriptor(vocabulary_.V, vocabulary_.K, 6, rng);
      const std::string metadata = "{\"place\":\"" + source + "/" + std::to_string(i) + "\"}";
      const ReferenceId id = c.Enrol(d, source, i, 1700000000000000000 + i, metadata, kTimeout);
      ASSERT_EQ(references_.count(id), 0u) << "reference id " << id << " handed out twice";
      references_[id] = d;
      enrolled_[id] = {source, i, metadata};
    }
  }

  std::map<ReferenceId, VladDescriptor> references_;
  std::map<ReferenceId, Enrolled> enrolled_;
};

TEST_F(MatcherServiceTest, AnswersQueriesWithTheOfflineTopK) {
  StartMatcher({"--top-k", "5", "--decide-on", "cosine", "--threshold", "0.5"});
  auto c = Connect();
  std::mt19937 rng(1);
  EnrolRandom(*c, 20, "camA", rng);
  EnrolRandom(*c, 20, "camB", rng);
  // The database numbers references from 1, in enrolment order.
  EXPECT_EQ(references_.begin()->first, 1u);
  EXPECT_EQ(references_.rbegin()->first, 40u);

  for (ReferenceId target : {3u, 17u, 22u, 39u}) {
    const VladDescriptor q = Perturbed(references_.at(target), 0.02f, rng);
    const client::QueryAnswer a = c->Query(q, {}, kTimeout);  // k = 0: the matcher's --top-k 5
    const std::vector<ExpectedMatch> expected = ExpectedTopK(q, references_, 5);
    EXPECT_EQ(expected.front().id, target);
    ExpectMatches(a, expected, enrolled_);
    EXPECT_EQ(a.known_place, expected.front().score >= 0.5f);
    EXPECT_FLOAT_EQ(a.threshold, 0.5f);
    EXPECT_EQ(a.matcher_id, matcher_id_);
    EXPECT_EQ(a.database_size, 40u);
    EXPECT_GE(a.match_ms, 0.f);
  }

  // Source filters and an explicit k.
  const VladDescriptor q = Perturbed(references_.at(5), 0.02f, rng);
  client::QueryOptions only_b;
  only_b.k = 3;
  only_b.include_sources = {"camB"};
  ExpectMatches(c->Query(q, only_b, kTimeout),
                ExpectedTopK(q, references_, 3, [&](ReferenceId id) { return enrolled_.at(id).source == "camB"; }),
                enrolled_);
  client::QueryOptions not_a;
  not_a.k = 7;
  not_a.exclude_sources = {"camA"};
  ExpectMatches(c->Query(q, not_a, kTimeout),
                ExpectedTopK(q, references_, 7, [&](ReferenceId id) { return enrolled_.at(id).source != "camA"; }),
                enrolled_);

  // A place never enrolled: known only if some reference happens to reach the threshold.
  const VladDescriptor unknown = RandomDescriptor(vocabulary_.V, vocabulary_.K, 6, rng);
  const client::QueryAnswer a = c->Query(unknown, {}, kTimeout);
  const std::vector<ExpectedMatch> expected = ExpectedTopK(unknown, references_, 5);
  ExpectMatches(a, expected, enrolled_);
  EXPECT_EQ(a.known_place, expected.front().score >= 0.5f);
}

TEST_F(MatcherServiceTest, LoopClosureQueriesLeaveOutTheRobotsOwnRecentFrames) {
  StartMatcher({"--top-k", "4"});
  auto c = Connect();
  std::mt19937 rng(11);
  // Robot r drives a route, one frame per second; robot o mapped part of it earlier.
  constexpr int64_t kSecond = 1000000000, kStart = 1700000000 * kSecond;
  for (int f = 0; f < 20; ++f) {
    const VladDescriptor d = RandomDescriptor(vocabulary_.V, vocabulary_.K, 6, rng);
    const ReferenceId id = c->Enrol(d, "r", f, kStart + f * kSecond, "r/" + std::to_string(f), kTimeout);
    references_[id] = d;
    enrolled_[id] = {"r", f, "r/" + std::to_string(f)};
  }
  EnrolRandom(*c, 10, "o", rng);
  // r at frame 19 queries with (nearly) the image it has just enrolled: without exclusion that
  // frame is the best match.
  const VladDescriptor q = Perturbed(references_.at(20), 0.02f, rng);
  const client::ReferenceFields self{"r", 19, kStart + 19 * kSecond, ""};
  EXPECT_EQ(c->Query(q, {}, kTimeout, self).matches.front().reference_id, 20u);

  client::QueryOptions last5;
  last5.exclude_recent_frames = 5;  // frames 15..19 of r
  ExpectMatches(c->Query(q, last5, kTimeout, self), ExpectedTopK(q, references_, 4, [&](ReferenceId id) {
                  return enrolled_.at(id).source != "r" || enrolled_.at(id).frame <= 14;
                }),
                enrolled_);
  client::QueryOptions young;
  young.exclude_recent_ns = 3 * kSecond + kSecond / 2;  // stamps after 15.5 s: frames 16..19
  ExpectMatches(c->Query(q, young, kTimeout, self), ExpectedTopK(q, references_, 4, [&](ReferenceId id) {
                  return enrolled_.at(id).source != "r" || enrolled_.at(id).frame <= 15;
                }),
                enrolled_);
  // Another robot asking the same leaves all of r's frames in.
  const client::ReferenceFields other{"o", 19, kStart + 19 * kSecond, ""};
  EXPECT_EQ(c->Query(q, last5, kTimeout, other).matches.front().reference_id, 20u);
  // Without a source the client refuses before sending.
  EXPECT_VPR_ERROR(c->Query(q, last5, kTimeout), "needs the query's source");
}

TEST_F(MatcherServiceTest, RemovesReferencesByIdAndBySourceOverDds) {
  StartMatcher({"--top-k", "5"});
  auto c = Connect();
  std::mt19937 rng(12);
  EnrolRandom(*c, 8, "old-run", rng);  // ids 1..8
  EnrolRandom(*c, 8, "new-run", rng);  // ids 9..16
  const VladDescriptor q = Perturbed(references_.at(12), 0.02f, rng);
  EXPECT_EQ(c->Query(q, {}, kTimeout).matches.front().reference_id, 12u);

  EXPECT_TRUE(c->Remove(12, kTimeout));
  EXPECT_FALSE(c->Remove(12, kTimeout));  // already gone
  EXPECT_FALSE(c->Remove(1000, kTimeout));
  references_.erase(12);
  ExpectMatches(c->Query(q, {}, kTimeout), ExpectedTopK(q, references_, 5), enrolled_);

  EXPECT_EQ(c->RemoveSource("old-run", kTimeout), 8u);
  EXPECT_EQ(c->RemoveSource("old-run", kTimeout), 0u);
  for (ReferenceId id = 1; id <= 8; ++id) references_.erase(id);
  const client::QueryAnswer after = c->Query(q, {}, kTimeout);
  ExpectMatches(after, ExpectedTopK(q, references_, 5), enrolled_);
  EXPECT_EQ(after.database_size, 7u);
  // A malformed command argument is refused with the reason; nothing changes.
  EXPECT_VPR_ERROR(c->Command("remove", kTimeout, "twelve"), "'twelve' is not a reference id");
  EXPECT_EQ(c->Query(q, {}, kTimeout).database_size, 7u);
  // Ids are never reused after a removal.
  EXPECT_EQ(c->Enrol(q, "new-run", 99, 0, "", kTimeout), 17u);

  // `vpr remove`: by id and by source, exit code 1 when an id names nothing.
  ChildProcess cli(VPR_CLI_EXE, {"remove", "--domain", std::to_string(domain_), "--id", "9", "--id", "12", "--source",
                                 "new-run"}, dir_.File("vpr_remove.log"));
  EXPECT_EQ(cli.WaitExit(kTimeout * 2), std::optional<int>(1)) << cli.Output();
  const std::string log = cli.Output();
  EXPECT_NE(log.find("reference 9: removed; database size 7\n"), std::string::npos) << log;
  EXPECT_NE(log.find("reference 12: no such reference; database size 7\n"), std::string::npos) << log;
  EXPECT_NE(log.find("source 'new-run': 7 references removed; database size 0\n"), std::string::npos) << log;
  EXPECT_EQ(c->Query(q, {}, kTimeout).database_size, 0u);

  // Bad usage is refused before anything is sent (exit 2).
  ChildProcess bad_id(VPR_CLI_EXE, {"remove", "--domain", std::to_string(domain_), "--id", "12x"},
                      dir_.File("vpr_remove_bad.log"));
  EXPECT_EQ(bad_id.WaitExit(kTimeout), std::optional<int>(2)) << bad_id.Output();
  EXPECT_NE(bad_id.Output().find("--id '12x' is not a reference id"), std::string::npos) << bad_id.Output();
  ChildProcess nothing(VPR_CLI_EXE, {"remove", "--domain", std::to_string(domain_)}, dir_.File("vpr_remove_none.log"));
  EXPECT_EQ(nothing.WaitExit(kTimeout), std::optional<int>(2)) << nothing.Output();
  EXPECT_NE(nothing.Output().find("nothing to remove"), std::string::npos) << nothing.Output();
}

TEST_F(MatcherServiceTest, HalfPrecisionMatcherScoresTheRoundedValues) {
  StartMatcher({"--half-precision", "--top-k", "3"});
  auto c = Connect();
  std::mt19937 rng(13);
  EnrolRandom(*c, 12, "cam", rng);
  EXPECT_NE(MatcherLog().find("values stored in half precision"), std::string::npos) << MatcherLog();
  // The offline top-k over the references as binary16 holds them.
  std::map<ReferenceId, VladDescriptor> rounded = references_;
  for (auto& [id, d] : rounded)
    for (float& v : d.values) v = HalfToFloatScalar(FloatToHalfScalar(v));
  for (ReferenceId target : {2u, 9u}) {
    const VladDescriptor q = Perturbed(references_.at(target), 0.02f, rng);
    const client::QueryAnswer a = c->Query(q, {}, kTimeout);
    const std::vector<ExpectedMatch> expected = ExpectedTopK(q, rounded, 3);
    ASSERT_EQ(a.matches.size(), 3u);
    EXPECT_EQ(a.matches.front().reference_id, target);
    for (size_t r = 0; r < 3; ++r) {
      EXPECT_EQ(a.matches[r].reference_id, expected[r].id);
      EXPECT_NEAR(a.matches[r].score, expected[r].score, 1e-5);
    }
  }
}

TEST_F(MatcherServiceTest, StreamsAsynchronousRequestsAndCollectsThemBySequenceNumber) {
  StartMatcher();
  auto c = Connect();
  std::mt19937 rng(2);
  // Enrolments streamed without waiting for each answer.
  std::vector<VladDescriptor> sent;
  std::vector<uint64_t> sequence;
  for (int i = 0; i < 50; ++i) {
    sent.push_back(RandomDescriptor(vocabulary_.V, vocabulary_.K, 5, rng));
    sequence.push_back(c->SendEnrol(sent.back(), {"stream", i, 0, "m" + std::to_string(i)}, kTimeout));
  }
  for (int i = 0; i < 50; ++i) {
    const ReferenceId id = c->WaitEnrolled(sequence[i], kTimeout);
    // One enrolling client: the matcher applies them in the order they were sent.
    EXPECT_EQ(id, static_cast<ReferenceId>(i + 1));
    references_[id] = sent[i];
    enrolled_[id] = {"stream", i, "m" + std::to_string(i)};
  }
  // Queries streamed, collected in reverse order.
  std::vector<VladDescriptor> queries;
  sequence.clear();
  for (int i = 0; i < 30; ++i) {
    queries.push_back(Perturbed(sent[(i * 7) % 50], 0.02f, rng));
    client::QueryOptions o;
    o.k = 4;
    sequence.push_back(c->SendQuery(queries.back(), o, kTimeout));
  }
  for (int i = 29; i >= 0; --i) ExpectMatches(c->WaitQuery(sequence[i], kTimeout), ExpectedTopK(queries[i], references_, 4), enrolled_);
  EXPECT_EQ(c->outstanding(), 0u);
}

TEST_F(MatcherServiceTest, TwoClientsEnrolAtOnce) {
  StartMatcher();
  auto left = Connect();
  auto right = Connect();
  ASSERT_NE(left->client_id(), right->client_id());
  constexpr int kEach = 40;
  std::map<ReferenceId, VladDescriptor> by_client[2];
  std::map<ReferenceId, Enrolled> fields[2];
  auto enrol = [&](client::MatcherClient* c, int side) noexcept {
    try {
      std::mt19937 rng(100 + side);
      const std::string source = side == 0 ? "left" : "right";
      std::vector<std::pair<uint64_t, VladDescriptor>> pending;
      for (int i = 0; i < kEach; ++i) {
        VladDescriptor d = RandomDescriptor(vocabulary_.V, vocabulary_.K, 6, rng);
        pending.emplace_back(c->SendEnrol(d, {source, i, 0, source + std::to_string(i)}, kTimeout), d);
      }
      for (int i = 0; i < kEach; ++i) {
        const ReferenceId id = c->WaitEnrolled(pending[i].first, kTimeout);
        by_client[side][id] = pending[i].second;
        fields[side][id] = {source, i, source + std::to_string(i)};
      }
    } catch (const std::exception& e) {
      ADD_FAILURE() << "client " << side << ": " << e.what();
    }
  };
  std::thread t0(enrol, left.get(), 0);
  std::thread t1(enrol, right.get(), 1);
  t0.join();
  t1.join();

  // Every id once, each client got its own answers.
  std::map<ReferenceId, VladDescriptor> all = by_client[0];
  all.insert(by_client[1].begin(), by_client[1].end());
  ASSERT_EQ(all.size(), 2u * kEach) << "the two clients were given overlapping reference ids";
  EXPECT_EQ(all.begin()->first, 1u);
  EXPECT_EQ(all.rbegin()->first, 2u * kEach);
  std::map<ReferenceId, Enrolled> everything = fields[0];
  everything.insert(fields[1].begin(), fields[1].end());

  std::mt19937 rng(3);
  for (int side = 0; side < 2; ++side) {
    ASSERT_EQ(by_client[side].size(), static_cast<size_t>(kEach));
    const VladDescriptor q = Perturbed(by_client[side].begin()->second, 0.02f, rng);
    client::QueryOptions o;
    o.k = 6;
    const client::QueryAnswer a = (side == 0 ? left : right)->Query(q, o, kTimeout);
    ExpectMatches(a, ExpectedTopK(q, all, 6), everything);
    EXPECT_EQ(a.database_size, 2u * kEach);
  }
}

TEST_F(MatcherServiceTest, PublishesStatusWithTheCounts) {
  StartMatcher();
  auto c = Connect();
  std::mt19937 rng(4);
  EnrolRandom(*c, 3, "cam", rng);
  for (int i = 0; i < 2; ++i) c->Query(Perturbed(references_.at(1), 0.01f, rng), {}, kTimeout);
  vpr_msgs::msg::Descriptor bad = client::QueryMessage(references_.at(1), vocabulary_.id, {});
  bad.vocabulary_id("00000000");
  EXPECT_EQ(c->WaitAnswer(c->SendDescriptor(bad, kTimeout), kTimeout).kind(), vpr_msgs::msg::ANSWER_ERROR);
  c->Command("ping", kTimeout);

  const vpr_msgs::msg::MatcherStatus s = c->WaitForStatus(
      [](const vpr_msgs::msg::MatcherStatus& m) { return m.enrolments() == 3 && m.queries() == 2 && m.rejected() == 1; },
      kTimeout);
  EXPECT_EQ(s.matcher_id(), matcher_id_);
  EXPECT_EQ(s.vocabulary_id(), vocabulary_.id);
  EXPECT_EQ(s.num_words(), 32u);
  EXPECT_EQ(s.dim(), 8u);
  EXPECT_EQ(s.database_size(), 3u);
  EXPECT_GT(s.uptime_ms(), 0u);
  // 6 descriptors answered (3 enrolments, 2 queries, 1 refusal): real, ordered percentiles.
  EXPECT_GT(s.latency_p50_ms(), 0.f);
  EXPECT_LE(s.latency_p50_ms(), s.latency_p90_ms());
  EXPECT_LE(s.latency_p90_ms(), s.latency_p99_ms());
  EXPECT_LT(s.latency_p99_ms(), 10000.f);

  // A client that joins later gets the latest status at once (transient local).
  client::MatcherClient late(ClientOptions());
  EXPECT_EQ(late.LatestStatus(kTimeout).database_size(), 3u);
}

// Answers are volatile: one written before the matcher's answer writer has matched a new client's
// reader is lost. WaitForMatcher's ping handshake proves that match, so a brand-new client's first
// request is always answered.
TEST_F(MatcherServiceTest, AFreshClientIsAnsweredRightAfterTheHandshake) {
  StartMatcher();
  std::mt19937 rng(6);
  for (int i = 0; i < 4; ++i) {
    client::MatcherClient c(ClientOptions());
    ASSERT_TRUE(c.WaitForMatcher(kTimeout)) << MatcherLog();
    const client::ShardsReady ready = c.shards_ready();
    EXPECT_EQ(ready.shard_count, 1u);
    EXPECT_EQ(ready.ready, (std::vector<uint32_t>{0}));
    EXPECT_TRUE(c.WaitForMatcher(Millis(0))) << "the handshake is remembered";
    // The first request, sent at once, with a deadline far below the test's generous one.
    EXPECT_EQ(c.Enrol(RandomDescriptor(vocabulary_.V, vocabulary_.K, 4, rng), "fresh", i, 0, "", Millis(3000)),
              static_cast<ReferenceId>(i + 1));
  }
}

TEST_F(MatcherServiceTest, AHandshakeExpectingMoreShardsThanAnswerIsIncomplete) {
  StartMatcher();
  client::ClientOptions o = ClientOptions();
  o.shards = 2;  // only one (unsharded) matcher runs
  client::MatcherClient c(o);
  EXPECT_FALSE(c.WaitForMatcher(Millis(1500)));
  const client::ShardsReady ready = c.shards_ready();
  EXPECT_EQ(ready.shard_count, 2u);
  EXPECT_EQ(ready.ready, (std::vector<uint32_t>{0})) << "shard 0 (the unsharded matcher) did not answer within 1.5 s";
  // Queries still go out and come back partial at their deadline.
  std::mt19937 rng(7);
  const client::QueryAnswer a = c.Query(RandomDescriptor(vocabulary_.V, vocabulary_.K, 4, rng), {}, Millis(300));
  EXPECT_TRUE(a.partial);
  EXPECT_EQ(a.shards_answered, (std::vector<uint32_t>{0}));
  EXPECT_EQ(a.error, "shard 1 of 2 did not answer within 300 ms");
}

TEST_F(MatcherServiceTest, ReportsNoMatcherWithinTheTimeout) {
  // Nothing started on this domain.
  client::MatcherClient c(ClientOptions());
  EXPECT_TRUE(c.UsesProfileTransportsOnly());
  std::mt19937 rng(5);
  EXPECT_FALSE(c.WaitForMatcher(Millis(200)));
  const std::string domain = "on domain " + std::to_string(domain_);
  EXPECT_VPR_ERROR(c.Query(RandomDescriptor(32, 8, 4, rng), {}, Millis(300)), "no matcher answered within 300 ms",
                   domain, "--domain");
  EXPECT_VPR_ERROR(c.Command("ping", Millis(250)), "no matcher answered within 250 ms", domain);
  EXPECT_VPR_ERROR(c.LatestStatus(Millis(200)), "no matcher status", domain);
}

}  // namespace
}  // namespace vpr::matcher_testing
