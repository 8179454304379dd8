// The client's wire adapters: requests built as the matcher expects them, answers read back.
#include "request_wire.h"

#include <gtest/gtest.h>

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

TEST(RequestWire, EnrolmentCarriesEverythingTheMatcherStores) {
  const vpr::msg::Descriptor m = EnrolmentMessage(Small(), "cafe0123", {"cam1", 17, 1500000000123456789, "{\"x\":1}"});
  EXPECT_EQ(m.role(), vpr::msg::ROLE_REFERENCE);
  EXPECT_EQ(m.vocabulary_id(), "cafe0123");
  EXPECT_EQ(m.num_words(), 6u);
  EXPECT_EQ(m.dim(), 2u);
  EXPECT_EQ(m.words(), (std::vector<int32_t>{0, 5}));
  EXPECT_EQ(m.values(), (std::vector<float>{1.f, 2.f, 3.f, 4.f}));
  EXPECT_EQ(m.source(), "cam1");
  EXPECT_EQ(m.frame(), 17);
  EXPECT_EQ(m.stamp().sec(), 1500000000);
  EXPECT_EQ(m.stamp().nanosec(), 123456789u);
  EXPECT_EQ(m.metadata(), "{\"x\":1}");
}

TEST(RequestWire, QueryCarriesItsParameters) {
  QueryOptions o;
  o.k = 7;
  o.include_sources = {"a", "b"};
  o.exclude_sources = {"c"};
  const vpr::msg::Descriptor m = QueryMessage(Small(), "cafe0123", o);
  EXPECT_EQ(m.role(), vpr::msg::ROLE_QUERY);
  EXPECT_EQ(m.top_k(), 7u);
  EXPECT_EQ(m.include_sources(), (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(m.exclude_sources(), (std::vector<std::string>{"c"}));
  EXPECT_EQ(m.exclude_recent_frames(), 0);
  EXPECT_EQ(m.exclude_recent_ns(), 0);
  // Loop closure: the exclusions travel with the query's own source, frame and stamp.
  o.exclude_recent_frames = 30;
  o.exclude_recent_ns = 4000000000;
  const vpr::msg::Descriptor loop = QueryMessage(Small(), "cafe0123", o, {"robot1", 99, 5000000000, ""});
  EXPECT_EQ(loop.exclude_recent_frames(), 30);
  EXPECT_EQ(loop.exclude_recent_ns(), 4000000000);
  EXPECT_EQ(loop.source(), "robot1");
  EXPECT_EQ(loop.frame(), 99);
  EXPECT_EQ(loop.stamp().sec(), 5);
  EXPECT_VPR_ERROR(QueryMessage(Small(), "cafe0123", o), "needs the query's source");
  o.exclude_recent_frames = -2;
  EXPECT_VPR_ERROR(QueryMessage(Small(), "cafe0123", o, {"robot1", 99, 0, ""}), "must be >= 0");
  o.exclude_recent_frames = 0;
  o.k = -1;
  EXPECT_VPR_ERROR(QueryMessage(Small(), "cafe0123", o), "k must be >= 0");
  EXPECT_VPR_ERROR(EnrolmentMessage(Small(), "", {}), "vocabulary id");
}

TEST(RequestWire, NegativeStampsFloorToWholeSeconds) {
  vpr::msg::Descriptor m;
  SetStamp(m, -1);
  EXPECT_EQ(m.stamp().sec(), -1);
  EXPECT_EQ(m.stamp().nanosec(), 999999999u);
  SetStamp(m, -2000000000);
  EXPECT_EQ(m.stamp().sec(), -2);
  EXPECT_EQ(m.stamp().nanosec(), 0u);
}

TEST(QueryAnswer, ReadsMatchesBack) {
  vpr::msg::Answer a;
  a.kind(vpr::msg::ANSWER_MATCHES);
  a.known_place(true);
  a.new_place_threshold(0.25f);
  a.match_ms(1.5f);
  a.matcher_id("m1");
  a.database_size(40);
  vpr::msg::Match m;
  m.reference_id(9);
  m.source("cam");
  m.frame(3);
  m.score(0.75f);
  m.metadata("meta");
  a.matches({m});
  const QueryAnswer q = ToQueryAnswer(a);
  EXPECT_TRUE(q.known_place);
  EXPECT_EQ(q.new_place_threshold, 0.25f);
  EXPECT_EQ(q.match_ms, 1.5f);
  EXPECT_EQ(q.matcher_id, "m1");
  EXPECT_EQ(q.database_size, 40u);
  ASSERT_EQ(q.matches.size(), 1u);
  EXPECT_EQ(q.matches[0].reference_id, 9u);
  EXPECT_EQ(q.matches[0].source, "cam");
  EXPECT_EQ(q.matches[0].frame, 3);
  EXPECT_EQ(q.matches[0].score, 0.75f);
  EXPECT_EQ(q.matches[0].metadata, "meta");
}

TEST(QueryAnswer, ErrorsBecomeVprErrorsWithTheMatchersReason) {
  vpr::msg::Answer a;
  a.kind(vpr::msg::ANSWER_ERROR);
  a.error("descriptor shape V=9 K=2 differs");
  a.matcher_id("m1");
  a.sequence_number(12);
  EXPECT_VPR_ERROR(ToQueryAnswer(a), "matcher 'm1' refused request 12: descriptor shape V=9 K=2 differs");
  a.kind(vpr::msg::ANSWER_DONE);
  EXPECT_VPR_ERROR(CheckAnswer(a, vpr::msg::ANSWER_ENROLLED), "with DONE where ENROLLED was expected");
  EXPECT_EQ(AnswerKindName(9), "9");
}

}  // namespace
}  // namespace vpr::client
