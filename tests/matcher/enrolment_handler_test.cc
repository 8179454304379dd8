// RequestHandler's enrolments (matcher/enrolment_handler.cc): idempotency keys, repeats inside one
// batch, map requests (query then enrol), the request's identity in every answer, and the rule that
// each topic carries only its own kinds. Expected ids and matches come from the order of the
// requests and from vpr::Score computed here.
#include <gtest/gtest.h>

#include "db/durable_database.h"
#include "dds/decode_guard.h"
#include "request_handler_fixture.h"

namespace vpr::matcher {
namespace {

// Requests handed over together, as the dispatcher does with enrolments waiting one after the other.
std::vector<ReceivedDescriptor> Batch(std::vector<vpr_msgs::msg::Descriptor> requests) {
  std::vector<ReceivedDescriptor> batch;
  uint64_t seq = 1;
  for (auto& r : requests) {
    ReceivedDescriptor d;
    d.request = std::move(r);
    d.request.client_id("c1");
    d.request.sequence_number(seq++);
    d.received = Clock::now();
    batch.push_back(std::move(d));
  }
  return batch;
}

vpr_msgs::msg::Descriptor EnrolMessage(const VladDescriptor& d, const std::string& source, int64_t frame,
                                       const std::string& key = "", bool allow_duplicate = false) {
  client::ReferenceFields f{source, frame, 1000 + frame, "m" + std::to_string(frame)};
  f.frame_id = source + "_optical";
  f.idempotency_key = key;
  f.allow_duplicate = allow_duplicate;
  return client::EnrolmentMessage(d, "1234abcd", f);
}

vpr_msgs::msg::Descriptor MapMessage(const VladDescriptor& d, const std::string& source, int64_t frame,
                                     bool new_only, const client::QueryOptions& o = {}) {
  client::ReferenceFields f{source, frame, 5000000000 + frame, "map" + std::to_string(frame)};
  f.frame_id = "base_camera";
  return client::MapMessage(d, "1234abcd", o, f, new_only);
}

TEST_F(RequestHandlerTest, ARepeatOfAStoredKeyGetsTheStoredIdAndAddsNothing) {
  std::mt19937 rng(21);
  const vpr_msgs::msg::Answer first = HandleOne(EnrolMessage(RandomDescriptor(kV, kK, 4, rng), "cam", 5));
  ASSERT_EQ(first.kind(), vpr_msgs::msg::ANSWER_ENROLLED) << first.error();
  EXPECT_EQ(first.reference_id(), 1u);
  EXPECT_FALSE(first.duplicate());
  // A retry (another descriptor even: the key decides): the same id, flagged, nothing stored.
  const vpr_msgs::msg::Answer retry = HandleOne(EnrolMessage(RandomDescriptor(kV, kK, 4, rng), "cam", 5));
  EXPECT_EQ(retry.kind(), vpr_msgs::msg::ANSWER_ENROLLED);
  EXPECT_EQ(retry.reference_id(), 1u);
  EXPECT_TRUE(retry.duplicate());
  EXPECT_EQ(retry.database_size(), 1u);
  EXPECT_EQ(database_->size(), 1u);
  EXPECT_EQ(database_->next_id(), 2u) << "a repeat consumes no id";
  // Another frame of the same source is another key.
  EXPECT_EQ(HandleOne(EnrolMessage(RandomDescriptor(kV, kK, 4, rng), "cam", 6)).reference_id(), 2u);
  // A key of its own overrides source + frame: same source and frame, new key -> new reference ...
  EXPECT_EQ(HandleOne(EnrolMessage(RandomDescriptor(kV, kK, 4, rng), "cam", 5, "lap2/5")).reference_id(), 3u);
  // ... and the same key from any source and frame is a repeat of it.
  const vpr_msgs::msg::Answer keyed = HandleOne(EnrolMessage(RandomDescriptor(kV, kK, 4, rng), "other", 9, "lap2/5"));
  EXPECT_EQ(keyed.reference_id(), 3u);
  EXPECT_TRUE(keyed.duplicate());
  // allow_duplicate stores it anyway; later repeats are answered with the lowest id of the key.
  const vpr_msgs::msg::Answer forced =
      HandleOne(EnrolMessage(RandomDescriptor(kV, kK, 4, rng), "cam", 5, "", /*allow_duplicate=*/true));
  EXPECT_EQ(forced.reference_id(), 4u);
  EXPECT_FALSE(forced.duplicate());
  EXPECT_EQ(HandleOne(EnrolMessage(RandomDescriptor(kV, kK, 4, rng), "cam", 5)).reference_id(), 1u);
  const RequestCounters c = handler_->counters();
  EXPECT_EQ(c.enrolments, 4u);
  EXPECT_EQ(c.duplicates, 3u);
  EXPECT_EQ(c.rejected, 0u);
  EXPECT_TRUE(log_.empty()) << "a repeat is not an error";
}

TEST_F(RequestHandlerTest, RepeatsInsideOneBatchGetTheIdOfTheirFirst) {
  std::mt19937 rng(22);
  std::vector<vpr_msgs::msg::Descriptor> requests;
  requests.push_back(EnrolMessage(RandomDescriptor(kV, kK, 4, rng), "cam", 1));        // id 1
  requests.push_back(EnrolMessage(RandomDescriptor(kV, kK, 4, rng), "cam", 1));        // repeat of 1
  requests.push_back(EnrolMessage(RandomDescriptor(kV, kK, 4, rng), "cam", 2));        // id 2
  requests.push_back(EnrolMessage(RandomDescriptor(kV, kK, 4, rng), "cam", 1, "", true));  // id 3, allowed
  requests.push_back(EnrolMessage(RandomDescriptor(kV, kK, 4, rng), "cam", 2));        // repeat of 2
  std::vector<ReceivedDescriptor> batch = Batch(std::move(requests));
  const std::vector<vpr_msgs::msg::Answer> a = handler_->HandleEnrolments(batch);
  ASSERT_EQ(a.size(), 5u);
  const std::vector<std::pair<ReferenceId, bool>> expected = {{1, false}, {1, true}, {2, false}, {3, false}, {2, true}};
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].kind(), vpr_msgs::msg::ANSWER_ENROLLED) << i << ": " << a[i].error();
    EXPECT_EQ(a[i].reference_id(), expected[i].first) << i;
    EXPECT_EQ(a[i].duplicate(), expected[i].second) << i;
    EXPECT_EQ(a[i].sequence_number(), i + 1);
  }
  EXPECT_EQ(database_->size(), 3u);
  EXPECT_EQ(handler_->counters().duplicates, 2u);
}

TEST(EnrolmentJournal, ARepeatWritesNothingToTheJournal) {
  vpr::testing::TempDir dir;
  DurableDatabaseOptions o;
  o.snapshot_file = dir.File("db.vprdb");
  o.journal_file = dir.File("db.vprdb.journal");
  o.database = {"1234abcd", kV, kK, 1};
  DurableDatabase durable(o);
  DatabaseWriter writer(durable);
  HandlerOptions h;
  Logger quiet({"vpr-matcher", "unit"}, [](const LogRecord&) {});
  h.log = &quiet;
  RequestHandler handler({"1234abcd", kV, kK}, durable.database(), writer, h);
  std::mt19937 rng(23);
  auto enrol = [&](int64_t frame) {
    std::vector<ReceivedDescriptor> b = Batch({EnrolMessage(RandomDescriptor(kV, kK, 4, rng), "cam", frame)});
    return handler.HandleEnrolments(b).front();
  };
  EXPECT_FALSE(enrol(1).duplicate());
  const uint64_t records = durable.journal_records(), bytes = durable.journal_bytes();
  EXPECT_EQ(records, 1u);
  const vpr_msgs::msg::Answer again = enrol(1);
  EXPECT_TRUE(again.duplicate());
  EXPECT_EQ(again.reference_id(), 1u);
  EXPECT_EQ(durable.journal_records(), records);
  EXPECT_EQ(durable.journal_bytes(), bytes);
  EXPECT_EQ(writer.journal_bytes(), bytes);
}

TEST_F(RequestHandlerTest, AMapRequestSearchesThenEnrolsInOneRequest) {
  std::mt19937 rng(24);
  std::map<ReferenceId, VladDescriptor> refs;
  for (int i = 0; i < 6; ++i) {
    refs[i + 1] = RandomDescriptor(kV, kK, 5, rng);
    ASSERT_EQ(HandleOne(EnrolMessage(refs[i + 1], "ref", i)).reference_id(), static_cast<ReferenceId>(i + 1));
  }
  // A place near reference 4, from another robot: its matches are the query's over the six
  // references, and it is enrolled as reference 7.
  const VladDescriptor near4 = Perturbed(refs[4], 0.01f, rng);
  client::QueryOptions k3;
  k3.k = 3;
  const vpr_msgs::msg::Answer a = HandleOne(MapMessage(near4, "robot", 40, false, k3));
  ASSERT_EQ(a.kind(), vpr_msgs::msg::ANSWER_MAPPED) << a.error();
  const auto expected = ExpectedTopK(near4, refs, 3);
  ASSERT_EQ(a.matches().size(), 3u);
  for (size_t r = 0; r < 3; ++r) {
    EXPECT_EQ(a.matches()[r].reference_id(), expected[r].id);
    EXPECT_NEAR(a.matches()[r].score(), expected[r].score, 1e-5);
  }
  EXPECT_EQ(a.matches()[0].reference_id(), 4u);
  EXPECT_TRUE(a.known_place());
  EXPECT_TRUE(a.enrolled());
  EXPECT_EQ(a.reference_id(), 7u);
  EXPECT_FALSE(a.duplicate());
  EXPECT_EQ(a.database_size(), 7u);
  ReferenceInfo info;
  ASSERT_TRUE(database_->GetInfo(7, &info));
  EXPECT_EQ(info.source, "robot");
  EXPECT_EQ(info.frame, 40);
  EXPECT_EQ(info.frame_id, "base_camera");
  EXPECT_EQ(info.stamp_ns, 5000000040);
  EXPECT_EQ(info.metadata, "map40");
  refs[7] = near4;

  // The retry of that request: not enrolled again, and its own reference is left out of the
  // matches, so it is answered as the first try was.
  const vpr_msgs::msg::Answer retry = HandleOne(MapMessage(near4, "robot", 40, false, k3));
  EXPECT_EQ(retry.kind(), vpr_msgs::msg::ANSWER_MAPPED);
  EXPECT_FALSE(retry.enrolled());
  EXPECT_TRUE(retry.duplicate());
  EXPECT_EQ(retry.reference_id(), 7u);
  ASSERT_EQ(retry.matches().size(), 3u);
  for (size_t r = 0; r < 3; ++r) EXPECT_EQ(retry.matches()[r].reference_id(), a.matches()[r].reference_id());
  EXPECT_EQ(database_->size(), 7u);

  // enrol_new_only: a known place is not enrolled, a new one is.
  const vpr_msgs::msg::Answer known = HandleOne(MapMessage(Perturbed(refs[2], 0.01f, rng), "robot", 41, true));
  EXPECT_TRUE(known.known_place());
  EXPECT_FALSE(known.enrolled());
  EXPECT_EQ(known.reference_id(), 0u);
  EXPECT_EQ(database_->size(), 7u);
  const VladDescriptor elsewhere = RandomDescriptor(kV, kK, 5, rng);
  const vpr_msgs::msg::Answer fresh = HandleOne(MapMessage(elsewhere, "robot", 42, true));
  EXPECT_EQ(fresh.known_place(), ExpectedTopK(elsewhere, refs, 1)[0].score >= 0.6f);
  ASSERT_FALSE(fresh.known_place()) << "the random place happens to look known; pick another seed";
  EXPECT_TRUE(fresh.enrolled());
  EXPECT_EQ(fresh.reference_id(), 8u);

  const RequestCounters c = handler_->counters();
  EXPECT_EQ(c.queries, 4u) << "every map request is answered with matches";
  EXPECT_EQ(c.enrolments, 8u);
  EXPECT_EQ(c.duplicates, 1u);
}

TEST_F(RequestHandlerTest, AMapRequestSeesTheEnrolmentsBeforeItInItsBatch) {
  std::mt19937 rng(25);
  const VladDescriptor d = RandomDescriptor(kV, kK, 5, rng);
  std::vector<vpr_msgs::msg::Descriptor> requests;
  requests.push_back(EnrolMessage(d, "cam", 1));
  requests.push_back(MapMessage(Perturbed(d, 0.01f, rng), "robot", 2, false));
  requests.push_back(EnrolMessage(RandomDescriptor(kV, kK, 5, rng), "cam", 3));
  std::vector<ReceivedDescriptor> batch = Batch(std::move(requests));
  const std::vector<vpr_msgs::msg::Answer> a = handler_->HandleEnrolments(batch);
  ASSERT_EQ(a[1].kind(), vpr_msgs::msg::ANSWER_MAPPED) << a[1].error();
  ASSERT_EQ(a[1].matches().size(), 1u) << "only the enrolment before it exists when it searches";
  EXPECT_EQ(a[1].matches()[0].reference_id(), 1u);
  EXPECT_EQ(a[1].reference_id(), 2u);
  EXPECT_EQ(a[2].reference_id(), 3u);
}

TEST_F(RequestHandlerTest, AMapRequestLeavesOutItsOwnRecentFrames) {
  std::mt19937 rng(26);
  std::map<ReferenceId, VladDescriptor> refs;
  for (int f = 0; f < 10; ++f) {
    refs[f + 1] = RandomDescriptor(kV, kK, 5, rng);
    HandleOne(EnrolMessage(refs[f + 1], "r", f));
  }
  client::QueryOptions o;
  o.k = 10;
  o.exclude_recent_frames = 4;  // frame 10 leaves out frames 7, 8, 9 of r (frame > 10 - 4)
  const VladDescriptor q = Perturbed(refs[9], 0.01f, rng);
  const vpr_msgs::msg::Answer a = HandleOne(MapMessage(q, "r", 10, false, o));
  ASSERT_EQ(a.kind(), vpr_msgs::msg::ANSWER_MAPPED) << a.error();
  const auto expected = ExpectedTopK(q, refs, 10, [](ReferenceId id) { return id <= 7; });  // frames 0..6
  ASSERT_EQ(a.matches().size(), expected.size());
  for (size_t r = 0; r < expected.size(); ++r) EXPECT_EQ(a.matches()[r].reference_id(), expected[r].id);
  EXPECT_TRUE(a.enrolled());
}

TEST_F(RequestHandlerTest, EveryAnswerCarriesTheRequestsIdentityAndMatchesTheirReferences) {
  std::mt19937 rng(27);
  const VladDescriptor d = RandomDescriptor(kV, kK, 5, rng);
  const vpr_msgs::msg::Answer e = HandleOne(EnrolMessage(d, "cam", 3));
  EXPECT_EQ(e.source(), "cam");
  EXPECT_EQ(e.frame(), 3);
  EXPECT_EQ(e.header().stamp().sec(), 0);
  EXPECT_EQ(e.header().stamp().nanosec(), 1003u);
  EXPECT_EQ(e.header().frame_id(), "cam_optical");
  EXPECT_EQ(e.wire_version(), 1u);

  client::ReferenceFields self{"robot", 12, 7500000000, ""};
  self.frame_id = "front";
  vpr_msgs::msg::Descriptor qm = client::QueryMessage(Perturbed(d, 0.01f, rng), "1234abcd", {}, self);
  const vpr_msgs::msg::Answer q = handler_->HandleQuery(qm, Clock::now());
  ASSERT_EQ(q.kind(), vpr_msgs::msg::ANSWER_MATCHES) << q.error();
  EXPECT_EQ(q.source(), "robot");
  EXPECT_EQ(q.frame(), 12);
  EXPECT_EQ(q.header().stamp().sec(), 7);
  EXPECT_EQ(q.header().stamp().nanosec(), 500000000u);
  EXPECT_EQ(q.header().frame_id(), "front");
  ASSERT_EQ(q.matches().size(), 1u);
  const vpr_msgs::msg::Match& m = q.matches()[0];
  EXPECT_EQ(m.source(), "cam");
  EXPECT_EQ(m.frame(), 3);
  EXPECT_EQ(m.header().stamp().nanosec(), 1003u);  // the reference's stamp, as enrolled
  EXPECT_EQ(m.header().frame_id(), "cam_optical");
  EXPECT_EQ(m.metadata(), "m3");
  EXPECT_EQ(m.cosine(), m.score()) << "neither the query nor the reference has region signatures";
  EXPECT_EQ(m.inliers(), 0u);
  EXPECT_EQ(q.decided_on(), "cosine");
  EXPECT_EQ(q.decision_value(), m.score());
  EXPECT_EQ(q.margin(), m.score()) << "no reference elsewhere: the runner-up counts as 0 (decision/margin.h)";
  EXPECT_FALSE(q.reranked());
  EXPECT_FALSE(q.sequence_valid());

  // A refusal says whose request it refuses too.
  VladDescriptor bad = d;
  bad.values[0] = std::nanf("");
  const vpr_msgs::msg::Answer r = HandleOne(EnrolMessage(bad, "cam", 4));
  EXPECT_EQ(r.kind(), vpr_msgs::msg::ANSWER_ERROR);
  EXPECT_EQ(r.source(), "cam");
  EXPECT_EQ(r.frame(), 4);
  EXPECT_EQ(r.header().frame_id(), "cam_optical");
  // And a ping is answered done, with its identity.
  vpr_msgs::msg::Descriptor ping = client::PingMessage();
  ping.client_id("c9");
  EXPECT_EQ(handler_->HandlePing(ping).kind(), vpr_msgs::msg::ANSWER_DONE);
  EXPECT_EQ(handler_->HandlePing(ping).client_id(), "c9");
}

TEST_F(RequestHandlerTest, EachTopicCarriesOnlyItsOwnKinds) {
  std::mt19937 rng(28);
  const VladDescriptor d = RandomDescriptor(kV, kK, 5, rng);
  // An enrolment arriving on the queries topic must not change the map.
  vpr_msgs::msg::Descriptor enrol = EnrolMessage(d, "cam", 1);
  const vpr_msgs::msg::Answer a = handler_->HandleQuery(enrol, Clock::now());
  EXPECT_EQ(a.kind(), vpr_msgs::msg::ANSWER_ERROR);
  EXPECT_NE(a.error().find("on the queries topic"), std::string::npos) << a.error();
  vpr_msgs::msg::Descriptor map = MapMessage(d, "cam", 1, false);
  EXPECT_EQ(handler_->HandleQuery(map, Clock::now()).kind(), vpr_msgs::msg::ANSWER_ERROR);
  EXPECT_EQ(database_->size(), 0u);
  // A query on the enrolments topic is refused as well (send it where queries go).
  const vpr_msgs::msg::Answer q = HandleOne(client::QueryMessage(d, "1234abcd", {}, {"cam", 1, 0, ""}));
  EXPECT_EQ(q.kind(), vpr_msgs::msg::ANSWER_ERROR);
  EXPECT_NE(q.error().find("a query on the enrolments topic"), std::string::npos) << q.error();
  EXPECT_EQ(handler_->counters().rejected, 3u);
}

TEST_F(RequestHandlerTest, UndecodableSamplesAreCountedApartAndTheirLinesLimited) {
  for (int i = 0; i < 15; ++i) {
    vpr_msgs::msg::Descriptor m;
    m.client_id("flood");
    m.sequence_number(static_cast<uint64_t>(i));
    dds::MarkUndecodable(m, "field 'include_sources': 70 entries, over the bound of 64");
    const vpr_msgs::msg::Answer a = HandleOne(std::move(m));
    EXPECT_EQ(a.kind(), vpr_msgs::msg::ANSWER_ERROR);
    EXPECT_EQ(a.error(), "the sample could not be decoded: field 'include_sources': 70 entries, over the bound of 64");
    EXPECT_EQ(a.client_id(), "flood");
  }
  const RequestCounters c = handler_->counters();
  EXPECT_EQ(c.refused_samples, 15u);
  EXPECT_EQ(c.rejected, 0u);
  EXPECT_EQ(log_.size(), 10u) << "at most 10 lines per 10 s";
  EXPECT_EQ(log_.front(),
            "warn: refused a sample from client 'flood' (sequence 0): the sample could not be decoded: "
            "field 'include_sources': 70 entries, over the bound of 64");
}

class EnrolmentShardTest : public RequestHandlerTest {
 protected:
  EnrolmentShardTest() : RequestHandlerTest("", ShardIdentity{1, 3}) {}
};

TEST_F(EnrolmentShardTest, AMapRequestIsSearchedByEveryShardAndEnrolledByItsOwner) {
  std::mt19937 rng(29);
  int64_t mine = 0, other = 0;
  while (matcher_testing::ExpectedShard("robot", mine, 3) != 1) ++mine;
  while (matcher_testing::ExpectedShard("robot", other, 3) == 1) ++other;
  const VladDescriptor d = RandomDescriptor(kV, kK, 5, rng);
  vpr_msgs::msg::Descriptor theirs = MapMessage(d, "robot", other, false);
  EXPECT_TRUE(handler_->IsMine(theirs)) << "every shard searches";
  const vpr_msgs::msg::Answer a = HandleOne(std::move(theirs));
  EXPECT_EQ(a.kind(), vpr_msgs::msg::ANSWER_MAPPED);
  EXPECT_FALSE(a.enrolled());
  EXPECT_EQ(a.reference_id(), 0u);
  EXPECT_EQ(database_->size(), 0u);
  const vpr_msgs::msg::Answer b = HandleOne(MapMessage(d, "robot", mine, false));
  EXPECT_TRUE(b.enrolled());
  EXPECT_EQ(b.reference_id(), 1u * 3 + 1) << "local id 1 of shard 1 of 3";
  EXPECT_EQ(handler_->counters().not_mine, 0u);
}

}  // namespace
}  // namespace vpr::matcher
