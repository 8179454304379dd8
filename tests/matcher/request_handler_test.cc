// RequestHandler over a real database, no DDS: answers checked against vpr::Score computed here.
#include "request_handler.h"

#include <gtest/gtest.h>

#include <thread>

#include "db/database_file.h"
#include "request_handler_fixture.h"

namespace vpr::matcher {
namespace {

TEST_F(RequestHandlerTest, EnrolsAndAnswersWithTheOfflineTopK) {
  std::mt19937 rng(1);
  std::map<ReferenceId, VladDescriptor> refs;
  for (int i = 0; i < 12; ++i) {
    const VladDescriptor d = RandomDescriptor(kV, kK, 5, rng);
    const vpr_msgs::msg::Answer a = Enrol(d, i < 6 ? "a" : "b", i, 100 + i);
    ASSERT_EQ(a.kind(), vpr_msgs::msg::ANSWER_ENROLLED) << a.error();
    EXPECT_EQ(a.reference_id(), static_cast<ReferenceId>(i + 1));
    EXPECT_EQ(a.client_id(), "c1");
    EXPECT_EQ(a.sequence_number(), 100u + i);
    EXPECT_EQ(a.database_size(), static_cast<uint64_t>(i + 1));
    EXPECT_EQ(a.matcher_id(), "unit");
    refs[a.reference_id()] = d;
  }
  const VladDescriptor q = Perturbed(refs[8], 0.01f, rng);
  const vpr_msgs::msg::Answer a = Query(q, {}, 5);  // k = 0: the default 3
  ASSERT_EQ(a.kind(), vpr_msgs::msg::ANSWER_MATCHES) << a.error();
  EXPECT_EQ(a.client_id(), "c2");
  EXPECT_EQ(a.sequence_number(), 5u);
  const auto expected = ExpectedTopK(q, refs, 3);
  ASSERT_EQ(a.matches().size(), 3u);
  EXPECT_EQ(expected[0].id, 8u);
  for (size_t r = 0; r < 3; ++r) {
    EXPECT_EQ(a.matches()[r].reference_id(), expected[r].id);
    EXPECT_NEAR(a.matches()[r].score(), expected[r].score, 1e-5);
    const int frame = static_cast<int>(expected[r].id) - 1;
    EXPECT_EQ(a.matches()[r].frame(), frame);
    EXPECT_EQ(a.matches()[r].source(), frame < 6 ? "a" : "b");
    EXPECT_EQ(a.matches()[r].metadata(), a.matches()[r].source() + "#" + std::to_string(frame));
  }
  EXPECT_EQ(a.known_place(), expected[0].score >= 0.6f);
  EXPECT_FLOAT_EQ(a.threshold(), 0.6f);

  client::QueryOptions only_a;
  only_a.k = 10;
  only_a.include_sources = {"a"};
  const vpr_msgs::msg::Answer fa = Query(q, only_a);
  const auto ea = ExpectedTopK(q, refs, 10, [](ReferenceId id) { return id <= 6; });
  ASSERT_EQ(fa.matches().size(), ea.size());
  for (size_t r = 0; r < ea.size(); ++r) EXPECT_EQ(fa.matches()[r].reference_id(), ea[r].id);

  const RequestCounters c = handler_->counters();
  EXPECT_EQ(c.enrolments, 12u);
  EXPECT_EQ(c.queries, 2u);
  EXPECT_EQ(c.rejected, 0u);
  EXPECT_TRUE(log_.empty());
}

TEST_F(RequestHandlerTest, EmptyDatabaseIsANewPlace) {
  std::mt19937 rng(2);
  const vpr_msgs::msg::Answer a = Query(RandomDescriptor(kV, kK, 3, rng), {});
  EXPECT_EQ(a.kind(), vpr_msgs::msg::ANSWER_MATCHES);
  EXPECT_TRUE(a.matches().empty());
  EXPECT_FALSE(a.known_place());
}

TEST_F(RequestHandlerTest, RefusesWithoutTouchingTheDatabase) {
  std::mt19937 rng(3);
  ASSERT_EQ(Enrol(RandomDescriptor(kV, kK, 4, rng), "a", 0).kind(), vpr_msgs::msg::ANSWER_ENROLLED);
  VladDescriptor bad = RandomDescriptor(kV, kK, 4, rng);
  bad.values[1] = std::nanf("");
  const vpr_msgs::msg::Answer a = Enrol(bad, "cam9", 31, 8);
  EXPECT_EQ(a.kind(), vpr_msgs::msg::ANSWER_ERROR);
  EXPECT_EQ(a.error(), "non-finite value nan at index 1");
  EXPECT_EQ(a.sequence_number(), 8u);
  EXPECT_EQ(database_->size(), 1u);
  EXPECT_EQ(database_->next_id(), 2u);
  ASSERT_EQ(log_.size(), 1u);
  EXPECT_EQ(log_[0],
            "warn: rejected source 'cam9' frame 31 from client 'c1' (sequence 8): non-finite value nan at index 1");
  EXPECT_EQ(handler_->counters().rejected, 1u);
  EXPECT_EQ(handler_->counters().enrolments, 1u);
}

TEST_F(RequestHandlerTest, TheSameRefusalFromOneClientIsLoggedOncePerWindowWithItsCount) {
  std::mt19937 rng(4);
  VladDescriptor bad = RandomDescriptor(kV, kK, 4, rng);
  bad.values[0] = std::nanf("");
  // 6 identical refusals within 10 s: one line; a different reason is its own line.
  for (int i = 0; i < 6; ++i) {
    now_ += std::chrono::seconds(1);
    EXPECT_EQ(Enrol(bad, "cam1", 100 + i, 10 + i).kind(), vpr_msgs::msg::ANSWER_ERROR);
  }
  VladDescriptor unsorted = RandomDescriptor(kV, kK, 4, rng);
  std::swap(unsorted.words[0], unsorted.words[1]);
  EXPECT_EQ(Enrol(unsorted, "cam1", 200, 20).kind(), vpr_msgs::msg::ANSWER_ERROR);
  EXPECT_EQ(handler_->counters().rejected, 7u);
  ASSERT_EQ(log_.size(), 2u);
  EXPECT_EQ(log_[0],
            "warn: rejected source 'cam1' frame 100 from client 'c1' (sequence 10): non-finite value nan at index 0");
  EXPECT_EQ(
      log_[1].rfind("warn: rejected source 'cam1' frame 200 from client 'c1' (sequence 20): word ids not sorted", 0),
      0u)
      << log_[1];
  // The first window (opened at second 1) has passed at second 11: the 5 repeats are counted, the last named.
  now_ += std::chrono::seconds(5);
  logger_.FlushRepeats();
  ASSERT_EQ(log_.size(), 3u);
  EXPECT_EQ(log_[2],
            "warn: rejected source 'cam1' frame 105 from client 'c1' (sequence 15): non-finite value nan at index 0 "
            "(repeated 5 times in the last 10 s)");
}

TEST_F(RequestHandlerTest, EnrolmentsHandledTogetherAnswerInOrderAndRefuseOnlyTheBadOnes) {
  std::mt19937 rng(9);
  std::vector<ReceivedDescriptor> batch;
  std::vector<VladDescriptor> sent;
  for (int i = 0; i < 5; ++i) {
    sent.push_back(RandomDescriptor(kV, kK, 4, rng));
    ReceivedDescriptor r;
    r.request = client::EnrolmentMessage(sent.back(), "1234abcd", {"cam", i, 0, "m" + std::to_string(i)});
    r.request.client_id("c1");
    r.request.sequence_number(10 + i);
    r.received = Clock::now();
    batch.push_back(std::move(r));
  }
  batch[1].request.values()[2] = std::nanf("");
  batch[3].request.kind(7);
  const std::vector<vpr_msgs::msg::Answer> answers = handler_->HandleEnrolments(batch);
  ASSERT_EQ(answers.size(), 5u);
  const std::vector<std::pair<size_t, ReferenceId>> enrolled = {{0, 1}, {2, 2}, {4, 3}};
  for (const auto& [i, id] : enrolled) {
    EXPECT_EQ(answers[i].kind(), vpr_msgs::msg::ANSWER_ENROLLED) << i << ": " << answers[i].error();
    EXPECT_EQ(answers[i].reference_id(), id);
    EXPECT_EQ(answers[i].sequence_number(), 10u + i);
    EXPECT_EQ(answers[i].database_size(), 3u);
    VladDescriptor stored;
    ASSERT_TRUE(database_->GetDescriptor(id, &stored));
    EXPECT_EQ(stored.values, sent[i].values);
    ReferenceInfo info;
    ASSERT_TRUE(database_->GetInfo(id, &info));
    EXPECT_EQ(info.frame, static_cast<int64_t>(i));
  }
  EXPECT_EQ(answers[1].kind(), vpr_msgs::msg::ANSWER_ERROR);
  EXPECT_EQ(answers[1].error(), "non-finite value nan at index 2");
  EXPECT_EQ(answers[1].sequence_number(), 11u);
  EXPECT_EQ(answers[3].kind(), vpr_msgs::msg::ANSWER_ERROR);
  EXPECT_NE(answers[3].error().find("unknown kind 7"), std::string::npos) << answers[3].error();
  EXPECT_EQ(database_->size(), 3u);
  EXPECT_EQ(handler_->counters().enrolments, 3u);
  EXPECT_EQ(handler_->counters().rejected, 2u);
}

TEST_F(RequestHandlerTest, RunsCommands) {
  EXPECT_EQ(Run("ping").kind(), vpr_msgs::msg::ANSWER_DONE);
  const vpr_msgs::msg::Answer save = Run("save");  // no snapshot path
  EXPECT_EQ(save.kind(), vpr_msgs::msg::ANSWER_ERROR);
  EXPECT_NE(save.error().find("--database"), std::string::npos) << save.error();
  const vpr_msgs::msg::Answer unknown = Run("reboot");
  EXPECT_EQ(unknown.kind(), vpr_msgs::msg::ANSWER_ERROR);
  EXPECT_EQ(unknown.error(), "unknown command 'reboot' (known: save, ping, remove, remove_source)");
  EXPECT_EQ(unknown.client_id(), "op");
  EXPECT_EQ(unknown.sequence_number(), 77u);
  EXPECT_EQ(handler_->counters().rejected, 1u);  // the failed save was not the request's fault
}

TEST_F(RequestHandlerTest, RemovesById) {
  std::mt19937 rng(6);
  std::map<ReferenceId, VladDescriptor> refs;
  for (int i = 0; i < 6; ++i) {
    const VladDescriptor d = RandomDescriptor(kV, kK, 5, rng);
    refs[Enrol(d, i < 3 ? "a" : "b", i).reference_id()] = d;
  }
  const vpr_msgs::msg::Answer gone = Run("remove", "2");
  EXPECT_EQ(gone.kind(), vpr_msgs::msg::ANSWER_DONE) << gone.error();
  EXPECT_EQ(gone.removed(), 1u);
  EXPECT_EQ(gone.database_size(), 5u);
  ASSERT_FALSE(log_.empty());
  EXPECT_EQ(log_.back(), "info: remove '2': 1 removed, database size 5 (client 'op', sequence 77)");
  EXPECT_EQ(Run("remove", "2").removed(), 0u);   // already gone: done, nothing removed
  EXPECT_EQ(Run("remove", "99").removed(), 0u);  // never enrolled
  EXPECT_EQ(handler_->counters().rejected, 0u);
  // The query that would find 2 now gets the best of the rest.
  refs.erase(2);
  const VladDescriptor q = Perturbed(refs.begin()->second, 0.0f, rng);
  client::QueryOptions all;
  all.k = 10;
  const vpr_msgs::msg::Answer a = Query(q, all);
  const auto expected = ExpectedTopK(q, refs, 10);
  ASSERT_EQ(a.matches().size(), 5u);
  for (size_t r = 0; r < expected.size(); ++r) EXPECT_EQ(a.matches()[r].reference_id(), expected[r].id);
}

TEST_F(RequestHandlerTest, RemovesASourceAndRefusesBadArguments) {
  std::mt19937 rng(7);
  for (int i = 0; i < 7; ++i) Enrol(RandomDescriptor(kV, kK, 5, rng), i < 4 ? "old-run" : "new-run", i);
  const vpr_msgs::msg::Answer a = Run("remove_source", "old-run");
  EXPECT_EQ(a.kind(), vpr_msgs::msg::ANSWER_DONE) << a.error();
  EXPECT_EQ(a.removed(), 4u);
  EXPECT_EQ(database_->size(), 3u);
  EXPECT_EQ(Run("remove_source", "old-run").removed(), 0u);
  EXPECT_EQ(Run("remove_source", "nobody").removed(), 0u);
  const std::vector<std::pair<std::pair<std::string, std::string>, std::string>> bad = {
      {{"remove", ""}, "'' is not a reference id"},
      {{"remove", "abc"}, "'abc' is not a reference id"},
      {{"remove", "-5"}, "'-5' is not a reference id"},
      {{"remove", " 5"}, "' 5' is not a reference id"},
      {{"remove", "0"}, "'0' is not a reference id"},
      {{"remove", "18446744073709551616"}, "'18446744073709551616' is not a reference id"},  // 2^64
      {{"remove_source", ""}, "remove_source needs the source name"},
      {{"remove_source", std::string(kMaxSourceLength + 1, 's')}, "exceeds the limit of 4096"},
  };
  for (const auto& [command, reason] : bad) {
    const vpr_msgs::msg::Answer r = Run(command.first, command.second);
    EXPECT_EQ(r.kind(), vpr_msgs::msg::ANSWER_ERROR) << command.first << " " << command.second;
    EXPECT_NE(r.error().find(reason), std::string::npos) << r.error();
  }
  EXPECT_EQ(database_->size(), 3u);
  EXPECT_EQ(handler_->counters().rejected, bad.size());
  // The largest id parses (and names no reference).
  EXPECT_EQ(Run("remove", "18446744073709551615").kind(), vpr_msgs::msg::ANSWER_DONE);
}

class RequestHandlerSnapshotTest : public RequestHandlerTest {
 protected:
  RequestHandlerSnapshotTest() : RequestHandlerTest(SnapshotPath()) {}
  static std::string SnapshotPath() {
    return (std::filesystem::temp_directory_path() / ("vpr_handler_" + std::to_string(::getpid()) + ".vprdb")).string();
  }
  ~RequestHandlerSnapshotTest() override { std::filesystem::remove(SnapshotPath()); }
};

TEST_F(RequestHandlerSnapshotTest, SaveWritesWhatWasEnrolled) {
  std::mt19937 rng(4);
  std::vector<VladDescriptor> ds;
  for (int i = 0; i < 4; ++i) {
    ds.push_back(RandomDescriptor(kV, kK, 4, rng));
    Enrol(ds.back(), "s", i);
  }
  ASSERT_EQ(Run("save").kind(), vpr_msgs::msg::ANSWER_DONE);
  const auto loaded = ReadDatabase(SnapshotPath(), "1234abcd", 1);
  ASSERT_EQ(loaded->size(), 4u);
  VladDescriptor got;
  ASSERT_TRUE(loaded->GetDescriptor(3, &got));
  EXPECT_EQ(got.words, ds[2].words);
  EXPECT_EQ(got.values, ds[2].values);
}

TEST_F(RequestHandlerTest, QueriesRunWhileEnrolmentsAreApplied) {
  std::mt19937 rng(5);
  std::vector<VladDescriptor> ds;
  for (int i = 0; i < 200; ++i) ds.push_back(RandomDescriptor(kV, kK, 4, rng));
  std::thread enroller([&] {
    for (int i = 0; i < 200; ++i) Enrol(ds[i], "s", i);
  });
  std::vector<std::thread> queriers;
  std::atomic<int> errors{0};
  for (int t = 0; t < 2; ++t)
    queriers.emplace_back([&] {
      for (int i = 0; i < 100; ++i)
        if (Query(ds[i], {}).kind() != vpr_msgs::msg::ANSWER_MATCHES) ++errors;
    });
  enroller.join();
  for (auto& t : queriers) t.join();
  EXPECT_EQ(errors.load(), 0);
  EXPECT_EQ(database_->size(), 200u);
  const auto ids = database_->Ids();
  EXPECT_EQ(ids.front(), 1u);
  EXPECT_EQ(ids.back(), 200u);
  EXPECT_EQ(handler_->counters().queries, 200u);
}

TEST_F(RequestHandlerTest, UnshardedTakesEveryEnrolmentAsShardZeroOfOne) {
  std::mt19937 rng(6);
  for (int frame = 0; frame < 20; ++frame) ASSERT_TRUE(Offer(RandomDescriptor(kV, kK, 3, rng), "cam", frame));
  const vpr_msgs::msg::Answer a = Enrol(RandomDescriptor(kV, kK, 3, rng), "cam", 99);
  EXPECT_EQ(a.reference_id(), 21u);
  EXPECT_EQ(a.shard_index(), 0u);
  EXPECT_EQ(a.shard_count(), 1u);
  EXPECT_EQ(handler_->counters().not_mine, 0u);
}

class RequestHandlerShardTest : public RequestHandlerTest {
 protected:
  RequestHandlerShardTest() : RequestHandlerTest("", ShardIdentity{1, 3}) {}
};

TEST_F(RequestHandlerShardTest, TakesOnlyItsEnrolmentsAndAnswersWithGlobalIds) {
  std::mt19937 rng(7);
  std::map<ReferenceId, VladDescriptor> mine;  // by global id
  std::map<ReferenceId, int64_t> frame_of;
  int others = 0;
  for (int64_t frame = 0; frame < 40; ++frame) {
    const VladDescriptor d = RandomDescriptor(kV, kK, 5, rng);
    const std::optional<vpr_msgs::msg::Answer> a = Offer(d, "cam", frame);
    // The rule, computed independently: CRC-32("cam\n<frame>") % 3 == 1.
    ASSERT_EQ(a.has_value(), ExpectedShard("cam", frame, 3) == 1) << "frame " << frame;
    if (!a) {
      ++others;
      continue;
    }
    ASSERT_EQ(a->kind(), vpr_msgs::msg::ANSWER_ENROLLED) << a->error();
    // The n-th reference of shard 1 of 3 gets global id n * 3 + 1.
    EXPECT_EQ(a->reference_id(), (mine.size() + 1) * 3 + 1);
    EXPECT_EQ(a->shard_index(), 1u);
    EXPECT_EQ(a->shard_count(), 3u);
    mine[a->reference_id()] = d;
    frame_of[a->reference_id()] = frame;
  }
  ASSERT_GT(mine.size(), 5u);
  ASSERT_GT(others, 15);
  EXPECT_EQ(database_->size(), mine.size());
  RequestCounters c = handler_->counters();
  EXPECT_EQ(c.enrolments, mine.size());
  EXPECT_EQ(c.not_mine, static_cast<uint64_t>(others));
  EXPECT_EQ(c.rejected, 0u);

  // A malformed enrolment owned by another shard is not this shard's to refuse.
  VladDescriptor bad = RandomDescriptor(kV, kK, 3, rng);
  bad.values[0] = std::nanf("");
  int64_t foreign = 0;
  while (ExpectedShard("cam", foreign, 3) == 1) ++foreign;
  EXPECT_FALSE(Offer(bad, "cam", foreign).has_value());
  EXPECT_EQ(handler_->counters().rejected, 0u);
  EXPECT_TRUE(log_.empty());

  // Every shard takes every query; the matches carry global ids.
  const ReferenceId target = std::next(mine.begin(), 2)->first;
  const VladDescriptor q = Perturbed(mine.at(target), 0.01f, rng);
  vpr_msgs::msg::Descriptor qm = client::QueryMessage(q, "1234abcd", {}, {"q", 0, 0, ""});
  EXPECT_TRUE(handler_->IsMine(qm));
  const vpr_msgs::msg::Answer a = Query(q, {});
  ASSERT_EQ(a.kind(), vpr_msgs::msg::ANSWER_MATCHES) << a.error();
  EXPECT_EQ(a.top_k(), 3u);  // the default k it searched with
  EXPECT_EQ(a.shard_index(), 1u);
  EXPECT_EQ(a.shard_count(), 3u);
  const auto expected = ExpectedTopK(q, mine, 3);
  EXPECT_EQ(expected[0].id, target);
  ASSERT_EQ(a.matches().size(), 3u);
  for (size_t r = 0; r < 3; ++r) {
    EXPECT_EQ(a.matches()[r].reference_id(), expected[r].id);
    EXPECT_EQ(a.matches()[r].frame(), frame_of.at(expected[r].id));
    EXPECT_NEAR(a.matches()[r].score(), expected[r].score, 1e-5);
  }
}

TEST_F(RequestHandlerShardTest, RemovesOnlyTheGlobalIdsOfThisShard) {
  std::mt19937 rng(8);
  std::vector<ReferenceId> mine;  // global ids
  for (int64_t frame = 0; mine.size() < 3; ++frame)
    if (const auto a = Offer(RandomDescriptor(kV, kK, 5, rng), "cam", frame)) mine.push_back(a->reference_id());
  ASSERT_EQ(mine, (std::vector<ReferenceId>{4, 7, 10}));  // local 1, 2, 3 of shard 1 of 3
  // Ids of shards 0 and 2 (9 = local 3 of shard 0, 8 = local 2 of shard 2) and 1 (local 0: no such
  // reference anywhere) are answered done, nothing removed, so the client hears every shard.
  for (const char* other : {"9", "8", "1"}) {
    const vpr_msgs::msg::Answer a = Run("remove", other);
    EXPECT_EQ(a.kind(), vpr_msgs::msg::ANSWER_DONE) << other << ": " << a.error();
    EXPECT_EQ(a.removed(), 0u) << other;
  }
  EXPECT_EQ(database_->size(), 3u);
  EXPECT_EQ(Run("remove", "7").removed(), 1u);
  EXPECT_EQ(database_->size(), 2u);
  ReferenceInfo info;
  EXPECT_FALSE(database_->GetInfo(2, &info));  // local id 2 is gone
  EXPECT_TRUE(database_->GetInfo(1, &info));
  EXPECT_TRUE(database_->GetInfo(3, &info));
}

}  // namespace
}  // namespace vpr::matcher
