// The client's wire adapters: requests built as the matcher expects them, answers read back.
#include "request_wire.h"

#include <gtest/gtest.h>

#include "dds/wire_time.h"
#include "query_answer.h"
#include "testing/test_support.h"

namespace vpr::client {
namespace {

VladDescriptor Small() {
  VladDescriptor d;
  d.V = 6;
  d.K = 2;
  d.words = {0, 5};
  d.values = {1.f, 2.f, 3.f, 4.f};
  return d;
}

RegionSignature TwoRegions() {
  RegionSignature s;
  s.count = 2;
  s.code_bytes = 3;
  s.boxes = {0, 2, 1, 4, 3, 5, 0, 1};
  s.codes = {9, 8, 7, 6, 5, 4};
  return s;
}

TEST(RequestWire, EnrolmentCarriesEverythingTheMatcherStores) {
  ReferenceFields f{"cam1", 17, 1500000000123456789, "{\"x\":1}"};
  f.frame_id = "cam1_optical";
  f.regions = TwoRegions();
  f.idempotency_key = "run7/17";
  f.allow_duplicate = true;
  const vpr_msgs::msg::Descriptor m = EnrolmentMessage(Small(), "cafe0123", f);
  EXPECT_EQ(m.wire_version(), 1u);
  EXPECT_EQ(m.kind(), vpr_msgs::msg::KIND_ENROL);
  EXPECT_EQ(m.vocabulary_id(), "cafe0123");
  EXPECT_EQ(m.num_words(), 6u);
  EXPECT_EQ(m.dim(), 2u);
  EXPECT_EQ(m.words(), (std::vector<int32_t>{0, 5}));
  EXPECT_EQ(m.values(), (std::vector<float>{1.f, 2.f, 3.f, 4.f}));
  EXPECT_EQ(m.source(), "cam1");
  EXPECT_EQ(m.frame(), 17);
  EXPECT_EQ(m.header().stamp().sec(), 1500000000);
  EXPECT_EQ(m.header().stamp().nanosec(), 123456789u);
  EXPECT_EQ(m.header().frame_id(), "cam1_optical");
  EXPECT_EQ(m.metadata(), "{\"x\":1}");
  EXPECT_EQ(m.regions().count(), 2);
  EXPECT_EQ(m.regions().code_bytes(), 3);
  EXPECT_EQ(m.regions().boxes(), (std::vector<uint8_t>{0, 2, 1, 4, 3, 5, 0, 1}));
  EXPECT_EQ(m.regions().codes(), (std::vector<uint8_t>{9, 8, 7, 6, 5, 4}));
  EXPECT_EQ(m.idempotency_key(), "run7/17");
  EXPECT_TRUE(m.allow_duplicate());
  // Enrolments carry no query parameters.
  EXPECT_EQ(m.top_k(), 0u);
  EXPECT_TRUE(m.include_sources().empty());
}

TEST(RequestWire, MapCarriesBothHalvesAndPingsCarryOnlyTheirKind) {
  QueryOptions o;
  o.k = 4;
  o.exclude_recent_frames = 10;
  ReferenceFields f{"robot2", 40, 7000000001, "pose"};
  f.frame_id = "base_camera";
  f.regions = TwoRegions();
  const vpr_msgs::msg::Descriptor m = MapMessage(Small(), "cafe0123", o, f, true);
  EXPECT_EQ(m.kind(), vpr_msgs::msg::KIND_MAP);
  EXPECT_TRUE(m.enrol_new_only());
  EXPECT_EQ(m.top_k(), 4u);
  EXPECT_EQ(m.exclude_recent_frames(), 10);
  EXPECT_EQ(m.regions().count(), 2);
  EXPECT_EQ(m.header().frame_id(), "base_camera");
  EXPECT_EQ(m.header().stamp().sec(), 7);
  EXPECT_EQ(m.header().stamp().nanosec(), 1u);
  // A query carries its region signature (it is re-ranked with it) but no enrolment fields.
  const vpr_msgs::msg::Descriptor q = QueryMessage(Small(), "cafe0123", o, f);
  EXPECT_EQ(q.regions().count(), 2);
  EXPECT_EQ(q.regions().boxes(), m.regions().boxes());
  EXPECT_EQ(q.regions().codes(), m.regions().codes());
  EXPECT_FALSE(q.enrol_new_only());
  const vpr_msgs::msg::Descriptor ping = PingMessage();
  EXPECT_EQ(ping.kind(), vpr_msgs::msg::KIND_PING);
  EXPECT_EQ(ping.wire_version(), 1u);
  EXPECT_TRUE(ping.words().empty());
  EXPECT_EQ(CommandMessage("save", "").wire_version(), 1u);
}

TEST(RequestWire, QueryCarriesItsParameters) {
  QueryOptions o;
  o.k = 7;
  o.include_sources = {"a", "b"};
  o.exclude_sources = {"c"};
  const vpr_msgs::msg::Descriptor m = QueryMessage(Small(), "cafe0123", o);
  EXPECT_EQ(m.kind(), vpr_msgs::msg::KIND_QUERY);
  EXPECT_EQ(m.top_k(), 7u);
  EXPECT_EQ(m.include_sources(), (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(m.exclude_sources(), (std::vector<std::string>{"c"}));
  EXPECT_EQ(m.exclude_recent_frames(), 0);
  EXPECT_EQ(m.exclude_recent_ns(), 0);
  // Loop closure: the exclusions travel with the query's own source, frame and stamp.
  o.exclude_recent_frames = 30;
  o.exclude_recent_ns = 4000000000;
  const vpr_msgs::msg::Descriptor loop = QueryMessage(Small(), "cafe0123", o, {"robot1", 99, 5000000000, ""});
  EXPECT_EQ(loop.exclude_recent_frames(), 30);
  EXPECT_EQ(loop.exclude_recent_ns(), 4000000000);
  EXPECT_EQ(loop.source(), "robot1");
  EXPECT_EQ(loop.frame(), 99);
  EXPECT_EQ(loop.header().stamp().sec(), 5);
  EXPECT_VPR_ERROR(QueryMessage(Small(), "cafe0123", o), "needs the query's source");
  o.exclude_recent_frames = -2;
  EXPECT_VPR_ERROR(QueryMessage(Small(), "cafe0123", o, {"robot1", 99, 0, ""}), "must be >= 0");
  o.exclude_recent_frames = 0;
  o.k = -1;
  EXPECT_VPR_ERROR(QueryMessage(Small(), "cafe0123", o), "k must be >= 0");
  EXPECT_VPR_ERROR(EnrolmentMessage(Small(), "", {}), "vocabulary id");
}

TEST(RequestWire, NegativeStampsFloorToWholeSeconds) {
  vpr_msgs::msg::Descriptor m = EnrolmentMessage(Small(), "cafe0123", {"cam", 0, -1, ""});
  EXPECT_EQ(m.header().stamp().sec(), -1);
  EXPECT_EQ(m.header().stamp().nanosec(), 999999999u);
  m = EnrolmentMessage(Small(), "cafe0123", {"cam", 0, -2000000000, ""});
  EXPECT_EQ(m.header().stamp().sec(), -2);
  EXPECT_EQ(m.header().stamp().nanosec(), 0u);
  EXPECT_EQ(dds::Nanoseconds(m.header().stamp()), -2000000000);
  EXPECT_EQ(dds::Nanoseconds(dds::ToTime(-1)), -1);
}

TEST(QueryAnswer, ReadsMatchesAndTheRequestsIdentityBack) {
  vpr_msgs::msg::Answer a;
  a.kind(vpr_msgs::msg::ANSWER_MATCHES);
  a.source("robot1");
  a.frame(77);
  a.header().stamp().sec(3);
  a.header().stamp().nanosec(4);
  a.header().frame_id("front_optical");
  a.known_place(true);
  a.decided_on("cosine");
  a.decision_value(0.75f);
  a.threshold(0.25f);
  a.match_ms(1.5f);
  a.matcher_id("m1");
  a.database_size(40);
  vpr_msgs::msg::Match m;
  m.reference_id(9);
  m.source("cam");
  m.frame(3);
  m.header().stamp().sec(-1);
  m.header().stamp().nanosec(500000000);
  m.header().frame_id("ref.jpg");
  m.score(0.75f);
  m.cosine(0.5f);
  m.inliers(12);
  m.metadata("meta");
  a.matches({m});
  const QueryAnswer q = ToQueryAnswer(a);
  EXPECT_EQ(q.source, "robot1");
  EXPECT_EQ(q.frame, 77);
  EXPECT_EQ(q.stamp_ns, 3000000004);
  EXPECT_EQ(q.frame_id, "front_optical");
  EXPECT_TRUE(q.known_place);
  EXPECT_EQ(q.decided_on, "cosine");
  EXPECT_EQ(q.decision_value, 0.75f);
  EXPECT_EQ(q.threshold, 0.25f);
  EXPECT_EQ(q.match_ms, 1.5f);
  EXPECT_EQ(q.matcher_id, "m1");
  EXPECT_EQ(q.database_size, 40u);
  ASSERT_EQ(q.matches.size(), 1u);
  EXPECT_EQ(q.matches[0].reference_id, 9u);
  EXPECT_EQ(q.matches[0].source, "cam");
  EXPECT_EQ(q.matches[0].frame, 3);
  EXPECT_EQ(q.matches[0].score, 0.75f);
  EXPECT_EQ(q.matches[0].stamp_ns, -500000000);
  EXPECT_EQ(q.matches[0].frame_id, "ref.jpg");
  EXPECT_EQ(q.matches[0].cosine, 0.5f);
  EXPECT_EQ(q.matches[0].inliers, 12u);
  EXPECT_EQ(q.matches[0].metadata, "meta");
  // A map request's answer: kind MAPPED, with what became of the enrolment.
  a.kind(vpr_msgs::msg::ANSWER_MAPPED);
  a.enrolled(true);
  a.reference_id(31);
  EXPECT_VPR_ERROR(ToQueryAnswer(a), "with MAPPED where MATCHES was expected");
  const QueryAnswer mapped = ToQueryAnswer(a, vpr_msgs::msg::ANSWER_MAPPED);
  EXPECT_TRUE(mapped.enrolled);
  EXPECT_EQ(mapped.reference_id, 31u);
  EXPECT_FALSE(mapped.duplicate);
  EXPECT_EQ(mapped.matches.size(), 1u);
}

TEST(QueryAnswer, ErrorsBecomeVprErrorsWithTheMatchersReason) {
  vpr_msgs::msg::Answer a;
  a.kind(vpr_msgs::msg::ANSWER_ERROR);
  a.error("descriptor shape V=9 K=2 differs");
  a.matcher_id("m1");
  a.sequence_number(12);
  EXPECT_VPR_ERROR(ToQueryAnswer(a), "matcher 'm1' refused request 12: descriptor shape V=9 K=2 differs");
  a.kind(vpr_msgs::msg::ANSWER_DONE);
  EXPECT_VPR_ERROR(CheckAnswer(a, vpr_msgs::msg::ANSWER_ENROLLED), "with DONE where ENROLLED was expected");
  EXPECT_EQ(AnswerKindName(9), "9");
}

}  // namespace
}  // namespace vpr::client
