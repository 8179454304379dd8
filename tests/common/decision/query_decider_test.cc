// The whole decision of one query (common/decision/query_decider.h) against a real reference
// database, on hand-made descriptors whose cosines are exact: one word, reference i is c_i times the
// unit vector e_i and the query is all ones (or its own row of scores), so a dot product is one
// product by 1 plus zeros. Signatures are the hand-built ones (tests/common/testing/hand_signature.h).
#include "decision/query_decider.h"

#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include "testing/hand_signature.h"
#include "testing/test_support.h"

namespace vpr {
namespace {

using testing::HandQuery;
using testing::HandReference;

constexpr int kK = 8;

VladDescriptor Values(std::vector<float> values) {
  values.resize(kK, 0.f);
  VladDescriptor d;
  d.V = 1;
  d.K = kK;
  d.words = {0};
  d.values = std::move(values);
  return d;
}

VladDescriptor Unit(int dim, float scale) {
  std::vector<float> v(kK, 0.f);
  v[dim] = scale;
  return Values(v);
}

std::unique_ptr<ReferenceDatabase> NewDatabase() {
  DatabaseOptions o;
  o.vocabulary_id = "vocab-test";
  o.V = 1;
  o.K = kK;
  o.threads = 1;
  return CreateDatabase(o);
}

ReferenceInfo Ref(const std::string& source, int64_t frame, RegionSignature regions = {}) {
  ReferenceInfo info;
  info.source = source;
  info.frame = frame;
  info.metadata = "m" + std::to_string(frame);
  info.regions = std::move(regions);
  return info;
}

DeciderQuery Query(VladDescriptor d, RegionSignature regions, const std::string& source, int64_t frame, int k) {
  DeciderQuery q;
  q.descriptor = std::move(d);
  q.regions = std::move(regions);
  q.source = source;
  q.frame = frame;
  q.params.k = k;
  return q;
}

// Six references (ids 1..6): cosines against the all-ones query and signatures
//   1 map 10  0.50  none                 -> final 0.50
//   2 map 11  0.45  none                 -> 0.45
//   3 map 20  0.40  the query's own (6 inliers of 6)      -> 0.40 + 0.3 = 0.70
//   4 other 20 0.42 the hand reference (4 inliers)        -> 0.42 + 0.3 * 4/6 = 0.62
//   5 map 30  0.10  none: 6th by cosine, outside the list of 5
//   6 map 22  0.39  the query's own      -> 0.69
class HandDecision : public ::testing::Test {
 protected:
  void SetUp() override {
    db_ = NewDatabase();
    const RegionSignature q = HandQuery(), r = HandReference();
    db_->Add(Ref("map", 10), Unit(0, 0.50f));
    db_->Add(Ref("map", 11), Unit(1, 0.45f));
    db_->Add(Ref("map", 20, q), Unit(2, 0.40f));
    db_->Add(Ref("other", 20, r), Unit(3, 0.42f));
    db_->Add(Ref("map", 30), Unit(4, 0.10f));
    db_->Add(Ref("map", 22, q), Unit(5, 0.39f));
    options_.single.candidates = 5;
    options_.single.weight = 0.3f;
    options_.single.tolerance = 1.f;
    options_.single.margin.window = 3;
    options_.decide_on = DecisionVariable::kMargin;
    options_.threshold = 0.07f;
  }
  DeciderAnswer Decide(int k, RegionSignature regions = HandQuery()) {
    QueryDecider decider(*db_, options_);
    return decider.Decide(Query(Values(std::vector<float>(kK, 1.f)), std::move(regions), "robot", 1, k));
  }
  std::unique_ptr<ReferenceDatabase> db_;
  DeciderOptions options_;
};

std::vector<ReferenceId> Ids(const DeciderAnswer& a) {
  std::vector<ReferenceId> ids;
  for (const Candidate& c : a.matches) ids.push_back(c.id);
  return ids;
}

TEST_F(HandDecision, RerankedListMarginAndDecision) {
  const DeciderAnswer a = Decide(6);
  // The list of 5 by final score, then reference 5 by cosine.
  EXPECT_EQ(Ids(a), (std::vector<ReferenceId>{3, 6, 4, 1, 2, 5}));
  ASSERT_EQ(a.list_size, 5u);
  ASSERT_EQ(a.infos.size(), 6u);
  EXPECT_EQ(a.infos[0].source, "map");
  EXPECT_EQ(a.infos[0].frame, 20);
  EXPECT_EQ(a.infos[0].metadata, "m20");
  EXPECT_TRUE(a.infos[0].regions.empty());  // not handed out
  EXPECT_EQ(a.infos[2].source, "other");
  EXPECT_NEAR(a.matches[0].score, 0.70f, 1e-6);
  EXPECT_FLOAT_EQ(a.matches[0].cosine, 0.40f);
  EXPECT_EQ(a.matches[0].inliers, 6);
  EXPECT_NEAR(a.matches[1].score, 0.69f, 1e-6);
  EXPECT_NEAR(a.matches[2].score, 0.42f + 0.3f * 4 / 6, 1e-6);
  EXPECT_EQ(a.matches[2].inliers, 4);
  EXPECT_FLOAT_EQ(a.matches[3].score, 0.50f);
  EXPECT_EQ(a.matches[3].inliers, -1);
  EXPECT_FLOAT_EQ(a.matches[5].score, 0.10f);  // outside the list: its cosine
  EXPECT_EQ(a.matches[5].inliers, -1);
  EXPECT_TRUE(a.reranked);
  EXPECT_EQ(a.without_signature, 2);
  EXPECT_FLOAT_EQ(a.best_cosine, 0.50f);
  // Best: map 20. Reference 6 (map 22) is its neighbour (+-3) and does not count; reference 4 has
  // the same frame number in another source, so it is outside: runner-up 0.62, margin 0.08.
  EXPECT_NEAR(a.margin, 0.70f - (0.42f + 0.2f), 1e-6);
  EXPECT_EQ(a.decided_on, DecisionVariable::kMargin);
  EXPECT_NEAR(a.decision_value, 0.08f, 1e-6);
  EXPECT_FLOAT_EQ(a.threshold, 0.07f);
  EXPECT_TRUE(a.known_place);
  EXPECT_FALSE(a.sequence_on);
  EXPECT_FALSE(a.sequence.valid);
}

TEST_F(HandDecision, TheListIsWholeEvenWhenFewerMatchesAreAsked) {
  const DeciderAnswer a = Decide(2);
  EXPECT_EQ(Ids(a), (std::vector<ReferenceId>{3, 6, 4, 1, 2}));
}

TEST_F(HandDecision, EachVariableAndItsThreshold) {
  for (const auto& [variable, value] : std::vector<std::pair<DecisionVariable, float>>{
           {DecisionVariable::kCosine, 0.50f}, {DecisionVariable::kReranked, 0.70f}, {DecisionVariable::kMargin, 0.08f}}) {
    options_.decide_on = variable;
    options_.threshold = value - 0.001f;
    const DeciderAnswer known = Decide(5);
    EXPECT_NEAR(known.decision_value, value, 1e-6) << ToString(variable);
    EXPECT_TRUE(known.known_place) << ToString(variable);
    options_.threshold = value + 0.001f;
    EXPECT_FALSE(Decide(5).known_place) << ToString(variable);
  }
}

TEST_F(HandDecision, WithoutAQuerySignatureTheCosinesDecide) {
  const DeciderAnswer a = Decide(6, RegionSignature{});
  EXPECT_FALSE(a.reranked);
  EXPECT_EQ(a.without_signature, 0);
  EXPECT_EQ(Ids(a), (std::vector<ReferenceId>{1, 2, 4, 3, 6, 5}));
  // Best map 10; map 11 is its neighbour; runner-up: other 20 (0.42).
  EXPECT_NEAR(a.margin, 0.08f, 1e-6);
  options_.single.rerank = false;
  EXPECT_FALSE(Decide(6).reranked);
}

TEST_F(HandDecision, FiltersApplyToTheList) {
  QueryDecider decider(*db_, options_);
  DeciderQuery q = Query(Values(std::vector<float>(kK, 1.f)), HandQuery(), "robot", 1, 5);
  q.params.exclude_sources = {"other"};
  const DeciderAnswer a = decider.Decide(std::move(q));
  // Without reference 4 the list is 1, 2, 3, 6, 5: 3 (0.70), 6 (0.69), 1, 2, 5; runner-up outside
  // map 17..23: 1 (0.50).
  EXPECT_EQ(Ids(a), (std::vector<ReferenceId>{3, 6, 1, 2, 5}));
  EXPECT_NEAR(a.margin, 0.20f, 1e-6);
}

TEST(QueryDecider, EmptyDatabaseDecidesNothing) {
  auto db = NewDatabase();
  DeciderOptions o;
  o.decide_on = DecisionVariable::kCosine;
  o.threshold = -1.f;
  QueryDecider decider(*db, o);
  const DeciderAnswer a = decider.Decide(Query(Unit(0, 1.f), {}, "robot", 0, 3));
  EXPECT_TRUE(a.matches.empty());
  EXPECT_FALSE(a.known_place);  // no value at all, even below a threshold of -1
  EXPECT_EQ(a.decision_value, 0.f);
}

// Sequences: map frames 0..5 (reference f = e_f, id f + 1); the query of frame f scores 0.9 against
// reference f and 0.1 against the others. L = 3, speed 1, margin window 1, a jump of more than 2
// frames restarts.
class HandSequence : public ::testing::Test {
 protected:
  void SetUp() override {
    db_ = NewDatabase();
    for (int f = 0; f < 6; ++f) db_->Add(Ref("map", f), Unit(f, 1.f));
    options_.sequence = true;
    options_.sequence_options.length = 3;
    options_.sequence_options.min_speed = options_.sequence_options.max_speed = 1.f;
    options_.sequence_options.max_frame_gap = 2;
    options_.sequence_options.margin_window = 1;
    options_.decide_on = DecisionVariable::kSequenceMargin;
    options_.threshold = 0.5f;
  }
  static DeciderQuery At(int64_t frame, int place, const std::string& source = "robot") {
    std::vector<float> v(kK, 0.1f);
    v[place] = 0.9f;
    return Query(Values(v), {}, source, frame, 3);
  }
  std::unique_ptr<ReferenceDatabase> db_;
  DeciderOptions options_;
};

TEST_F(HandSequence, GrowsToLAndRestartsOnAGap) {
  QueryDecider decider(*db_, options_);
  const DeciderAnswer a0 = decider.Decide(At(0, 0));
  ASSERT_TRUE(a0.sequence_on);
  ASSERT_TRUE(a0.sequence.valid);
  EXPECT_TRUE(a0.sequence.restarted);
  EXPECT_EQ(a0.sequence.length, 1);
  EXPECT_EQ(a0.sequence.best.frame, 0);
  EXPECT_EQ(a0.sequence_reference_id, 1u);
  decider.Decide(At(1, 1));
  const DeciderAnswer a2 = decider.Decide(At(2, 2));
  EXPECT_FALSE(a2.sequence.restarted);
  EXPECT_EQ(a2.sequence.length, 3);
  // End 2: (0.9 + 0.9 + 0.9) / 3; every end outside 1..3 has only 0.1s (end 0 too: two of its three
  // points are off the map, one fewer than half), so the margin is 0.8.
  EXPECT_EQ(a2.sequence.best.source, "map");
  EXPECT_EQ(a2.sequence.best.frame, 2);
  EXPECT_NEAR(a2.sequence.best.score, 0.9f, 1e-6);
  EXPECT_NEAR(a2.sequence.margin, 0.8f, 1e-6);
  EXPECT_EQ(a2.sequence_reference_id, 3u);
  EXPECT_EQ(a2.decided_on, DecisionVariable::kSequenceMargin);
  EXPECT_NEAR(a2.decision_value, 0.8f, 1e-6);
  EXPECT_TRUE(a2.known_place);
  // Frame 5 is 3 after frame 2: a restart, and the sequence says it has 1 query.
  const DeciderAnswer a5 = decider.Decide(At(5, 3));
  EXPECT_TRUE(a5.sequence.restarted);
  EXPECT_EQ(a5.sequence.length, 1);
  EXPECT_EQ(a5.sequence.best.frame, 3);
  EXPECT_EQ(a5.sequence_reference_id, 4u);
  // Within the gap: frame 7 continues (length 2; speed 1 puts frame 5's point 2 before the end, so
  // end 5 = (0.9 + 0.9) / 2).
  const DeciderAnswer a7 = decider.Decide(At(7, 5));
  EXPECT_FALSE(a7.sequence.restarted);
  EXPECT_EQ(a7.sequence.length, 2);
  EXPECT_EQ(a7.sequence.best.frame, 5);
}

TEST_F(HandSequence, SourcesHaveTheirOwnStreams) {
  QueryDecider decider(*db_, options_);
  decider.Decide(At(0, 0, "a"));
  decider.Decide(At(100, 3, "b"));  // another robot: no effect on a's stream
  EXPECT_EQ(decider.Decide(At(1, 1, "a")).sequence.length, 2);
  EXPECT_EQ(decider.Decide(At(101, 4, "b")).sequence.length, 2);
}

TEST_F(HandSequence, ALoopClosureSequenceLeavesOutTheRobotsRecentFrames) {
  // Robot "map" queries its own map at frame 5 without its last 3 frames (3, 4, 5): the rows hold
  // frames 0..2 only, so the sequence cannot end at 5.
  QueryDecider decider(*db_, options_);
  DeciderQuery q = At(5, 5, "map");
  q.params.recent.last_frames = 3;
  const DeciderAnswer a = decider.Decide(std::move(q));
  ASSERT_TRUE(a.sequence.valid);
  EXPECT_LE(a.sequence.best.frame, 2);
  for (const Candidate& c : a.matches) EXPECT_LE(c.frame, 2);
}

TEST_F(HandSequence, TicketsKeepASourcesOrderAcrossThreads) {
  // The sequential run, then the same queries decided on threads started in reverse order with
  // tickets taken in stream order: every answer is the same.
  std::vector<DeciderQuery> queries;
  for (int f = 0; f < 12; ++f) queries.push_back(At(f, f % 6, f % 2 ? "a" : "b"));
  std::vector<DeciderAnswer> sequential;
  {
    QueryDecider decider(*db_, options_);
    for (const DeciderQuery& q : queries) sequential.push_back(decider.Decide(q));
  }
  QueryDecider decider(*db_, options_);
  std::vector<QueryDecider::Ticket> tickets;
  for (const DeciderQuery& q : queries) tickets.push_back(decider.Admit(q.source));
  std::vector<DeciderAnswer> threaded(queries.size());
  std::vector<std::thread> threads;
  for (size_t i = queries.size(); i-- > 0;)
    threads.emplace_back([&, i] { threaded[i] = decider.Decide(queries[i], std::move(tickets[i])); });
  for (std::thread& t : threads) t.join();
  for (size_t i = 0; i < queries.size(); ++i) {
    EXPECT_EQ(threaded[i].sequence.length, sequential[i].sequence.length) << "query " << i;
    EXPECT_EQ(threaded[i].sequence.restarted, sequential[i].sequence.restarted) << "query " << i;
    EXPECT_EQ(threaded[i].sequence.best.frame, sequential[i].sequence.best.frame) << "query " << i;
    EXPECT_EQ(threaded[i].sequence.margin, sequential[i].sequence.margin) << "query " << i;
  }
  EXPECT_EQ(threaded.back().sequence.length, 3);
}

TEST_F(HandSequence, AFailedQueryPassesItsTurnOn) {
  QueryDecider decider(*db_, options_);
  QueryDecider::Ticket first = decider.Admit("robot");
  QueryDecider::Ticket second = decider.Admit("robot");
  DeciderQuery bad = At(0, 0);
  bad.descriptor.K = 3;  // another shape: the database refuses it
  EXPECT_VPR_ERROR(decider.Decide(std::move(bad), std::move(first)), "shape");
  const DeciderAnswer a = decider.Decide(At(1, 1), std::move(second));  // does not wait forever
  EXPECT_EQ(a.sequence.length, 1);
}

TEST_F(HandSequence, MisusedTicketsAndOptionsAreRefused) {
  QueryDecider decider(*db_, options_);
  EXPECT_VPR_ERROR(decider.Decide(At(0, 0, "a"), decider.Admit("b")), "source 'a'", "ticket of source 'b'");
  EXPECT_VPR_ERROR(decider.Decide(At(0, 0, "a"), QueryDecider::Ticket{}), "without its ticket");
  DeciderOptions o = options_;
  o.sequence = false;
  EXPECT_VPR_ERROR(QueryDecider(*db_, o), "'sequence-margin' needs sequence matching");
  o.decide_on = DecisionVariable::kMargin;
  o.threshold = NAN;
  EXPECT_VPR_ERROR(QueryDecider(*db_, o), "threshold");
  DeciderQuery q = At(0, 0);
  q.regions.count = 2;  // claims regions it does not hold
  EXPECT_VPR_ERROR(decider.Decide(std::move(q)), "query's region signature");
}

}  // namespace
}  // namespace vpr
