// kill -9 of the real vpr-matcher in the middle of a stream of enrolments: after a restart on the
// same --database, every enrolment and removal it acknowledged is there, bit for bit, nothing it did
// not receive is, and queries answer exactly as before the crash.
#include <gtest/gtest.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <thread>

#include "db/database_file.h"
#include "matcher_fixture.h"

namespace vpr::matcher_testing {
namespace {

class MatcherCrashTest : public MatcherFixture {
 protected:
  std::string db_path() const { return dir_.File("refs.vprdb"); }
};

struct Sent {
  VladDescriptor descriptor;
  std::string metadata;
};

TEST_F(MatcherCrashTest, Kill9MidStreamLosesNoAcknowledgedChange) {
  StartMatcher({"--database", db_path()});
  std::mt19937 rng(31);
  std::map<ReferenceId, VladDescriptor> acknowledged;     // id -> descriptor, every ENROLLED answer
  std::map<std::pair<std::string, int64_t>, Sent> sent;  // (source, frame) -> what went out
  std::set<ReferenceId> removed;
  std::vector<VladDescriptor> queries;
  std::vector<client::QueryAnswer> before;
  client::QueryOptions map_only;
  map_only.k = 5;
  map_only.include_sources = {"map"};
  size_t stream_sent = 0, stream_acknowledged = 0;
  {
    auto c = Connect();
    // A map of 60 references, two of them then removed (durably: acknowledged), and the answers
    // of 8 queries against it.
    for (int f = 0; f < 60; ++f) {
      const VladDescriptor d = RandomDescriptor(vocabulary_.V, vocabulary_.K, 6, rng);
      const std::string metadata = "map/" + std::to_string(f);
      acknowledged[c->Enrol(d, "map", f, 1000 + f, metadata, kTimeout)] = d;
      sent[{"map", f}] = {d, metadata};
    }
    for (ReferenceId id : {7u, 33u}) {
      ASSERT_TRUE(c->Remove(id, kTimeout));
      acknowledged.erase(id);
      removed.insert(id);
    }
    for (int i = 0; i < 8; ++i) {
      queries.push_back(Perturbed(acknowledged.at(1 + 7 * i), 0.05f, rng));
      before.push_back(c->Query(queries.back(), map_only, kTimeout));
    }

    // A robot streams 2000 enrolments, 32 in flight; the matcher is killed once 300 are answered.
    constexpr size_t kStream = 2000, kWindow = 32, kKillAfter = 300;
    std::vector<uint64_t> sequence;
    size_t collected = 0;
    bool killed = false;
    while (!killed) {
      ASSERT_LT(collected, kStream) << "the stream ended before the kill";
      if (!killed && stream_sent < kStream && stream_sent - collected < kWindow) {
        const VladDescriptor d = RandomDescriptor(vocabulary_.V, vocabulary_.K, 6, rng);
        const auto frame = static_cast<int64_t>(stream_sent);
        const std::string metadata = "robot/" + std::to_string(frame);
        sent[{"robot", frame}] = {d, metadata};
        sequence.push_back(c->SendEnrol(d, {"robot", frame, 5000 + frame, metadata}, kTimeout));
        ++stream_sent;
        continue;
      }
      const vpr_msgs::msg::Answer a = c->WaitAnswer(sequence[collected], kTimeout);
      ASSERT_EQ(a.kind(), vpr_msgs::msg::ANSWER_ENROLLED) << a.error();
      acknowledged[a.reference_id()] = sent.at({"robot", static_cast<int64_t>(collected)}).descriptor;
      ++collected;
      ++stream_acknowledged;
      if (stream_acknowledged == kKillAfter) {
        ASSERT_EQ(matcher_->Kill(), 128 + SIGKILL);
        killed = true;
      }
    }
    // An answer the matcher wrote before dying may still be on its way: it counts as acknowledged.
    std::this_thread::sleep_for(Millis(1000));
    for (; collected < sequence.size(); ++collected) {
      const std::optional<vpr_msgs::msg::Answer> a = c->TryTakeAnswer(sequence[collected]);
      if (!a) continue;
      ASSERT_EQ(a->kind(), vpr_msgs::msg::ANSWER_ENROLLED) << a->error();
      acknowledged[a->reference_id()] = sent.at({"robot", static_cast<int64_t>(collected)}).descriptor;
      ++stream_acknowledged;
    }
    // The kill came mid-stream: requests were still in flight.
    EXPECT_LT(stream_acknowledged, stream_sent);
  }

  StartMatcher({"--database", db_path()}, "restart.log");
  auto c = Connect();
  const uint64_t restored = c->LatestStatus(kTimeout).database_size();
  const std::string log = matcher_->Output();
  EXPECT_NE(log.find(std::to_string(restored) + " references loaded from " + db_path()), std::string::npos) << log;
  EXPECT_NE(log.find("records replayed from journal"), std::string::npos) << log;

  // What it holds, read back from the snapshot it writes now.
  c->Command("save", kTimeout);
  const std::unique_ptr<ReferenceDatabase> db = ReadDatabase(db_path(), vocabulary_.id, 1);
  EXPECT_EQ(db->size(), restored);
  for (const auto& [id, descriptor] : acknowledged) {
    VladDescriptor got;
    ASSERT_TRUE(db->GetDescriptor(id, &got)) << "acknowledged reference " << id << " lost in the crash";
    EXPECT_EQ(got.words, descriptor.words) << "reference " << id;
    EXPECT_EQ(got.values, descriptor.values) << "reference " << id;
  }
  for (ReferenceId id : removed) {
    ReferenceInfo info;
    EXPECT_FALSE(db->GetInfo(id, &info)) << "removed reference " << id << " came back";
  }
  // Anything beyond the acknowledged is an enrolment journalled but not yet answered at the kill:
  // exactly as sent, and never more than were in flight.
  std::map<ReferenceId, VladDescriptor> held;
  db->VisitAll([&](const ReferenceInfo& info, const VladDescriptor& d) {
    const auto it = sent.find({info.source, info.frame});
    ASSERT_NE(it, sent.end()) << "reference " << info.id << " (" << info.source << " " << info.frame
                              << ") was never sent";
    EXPECT_EQ(d.words, it->second.descriptor.words) << "reference " << info.id;
    EXPECT_EQ(d.values, it->second.descriptor.values) << "reference " << info.id;
    EXPECT_EQ(info.metadata, it->second.metadata);
    held[info.id] = d;
  });
  std::printf("killed after %zu of %zu streamed enrolments were acknowledged; %zu references held after the restart, "
              "%zu acknowledged in all\n", stream_acknowledged, stream_sent, held.size(), acknowledged.size());
  EXPECT_GE(held.size(), acknowledged.size());
  EXPECT_LE(held.size(), acknowledged.size() + 32);

  // The same answers as before the crash, and the offline top-k over everything held.
  for (size_t i = 0; i < queries.size(); ++i) {
    const client::QueryAnswer after = c->Query(queries[i], map_only, kTimeout);
    ASSERT_EQ(after.matches.size(), before[i].matches.size());
    for (size_t r = 0; r < after.matches.size(); ++r) {
      EXPECT_EQ(after.matches[r].reference_id, before[i].matches[r].reference_id) << "query " << i << " rank " << r;
      EXPECT_EQ(after.matches[r].score, before[i].matches[r].score) << "query " << i << " rank " << r;
    }
    client::QueryOptions all;
    all.k = 5;
    const client::QueryAnswer everything = c->Query(queries[i], all, kTimeout);
    const std::vector<ExpectedMatch> expected = ExpectedTopK(queries[i], held, 5);
    ASSERT_EQ(everything.matches.size(), expected.size());
    for (size_t r = 0; r < expected.size(); ++r) EXPECT_EQ(everything.matches[r].reference_id, expected[r].id);
  }
  // Ids go on above every id handed out before the crash.
  const ReferenceId next = c->Enrol(queries[0], "map", 999, 0, "", kTimeout);
  EXPECT_GT(next, held.rbegin()->first);
  c.reset();
  EXPECT_EQ(matcher_->Terminate(), 0) << matcher_->Output();
  CleanSharedMemoryOfTheDead();
}

}  // namespace
}  // namespace vpr::matcher_testing
