// The real vpr-matcher over loopback DDS decides like the library (issue 12): its re-ranked
// matches, margin, sequence fields and decision equal QueryDecider's on an in-memory database of
// the same references, fed the same queries in the same order; inliers counted by hand on a small
// signature; a frame gap restarts the source's sequence.
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "db/reference_database.h"
#include "decision/query_decider.h"
#include "matcher_fixture.h"
#include "rerank/region_code.h"

namespace vpr::matcher_testing {
namespace {

// Region i: code byte 0 = codes[i] (the other 63 bytes 0, so code distances are those of the
// bytes), box rows [rows[i], rows[i] + 1) x columns [0, 1).
RegionSignature Signature(const std::vector<uint8_t>& codes, const std::vector<uint8_t>& rows) {
  RegionSignature s;
  s.count = static_cast<int>(codes.size());
  s.code_bytes = kRegionCodeBytes;
  s.codes.assign(codes.size() * kRegionCodeBytes, 0);
  for (size_t i = 0; i < codes.size(); ++i) s.codes[i * kRegionCodeBytes] = codes[i];
  for (uint8_t r : rows) s.boxes.insert(s.boxes.end(), {r, static_cast<uint8_t>(r + 1), 0, 1});
  return s;
}

struct Reference {
  std::string source;
  int64_t frame = 0;
  VladDescriptor descriptor;
  RegionSignature regions;
};

class MatcherDecisionTest : public MatcherFixture {
 protected:
  // Enrols `refs` in the matcher and in `library_` (same order, so the same ids from 1).
  void EnrolBoth(client::MatcherClient& c, const std::vector<Reference>& refs) {
    DatabaseOptions d;
    d.vocabulary_id = vocabulary_.id;
    d.V = vocabulary_.V;
    d.K = vocabulary_.K;
    d.threads = 1;
    library_ = CreateDatabase(d);
    for (const Reference& r : refs) {
      client::ReferenceFields f{r.source, r.frame, 1000 + r.frame, ""};
      f.regions = r.regions;
      const ReferenceId id = c.Enrol(r.descriptor, f, kTimeout);
      ReferenceInfo info;
      info.source = r.source;
      info.frame = r.frame;
      info.stamp_ns = 1000 + r.frame;
      info.regions = r.regions;
      ASSERT_EQ(library_->Add(info, r.descriptor), id);
    }
  }

  // The query through the matcher and through `decider`; every decision field compared.
  client::QueryAnswer QueryBoth(client::MatcherClient& c, QueryDecider& decider, const VladDescriptor& d,
                                const RegionSignature& regions, const std::string& source, int64_t frame) {
    client::ReferenceFields f{source, frame, 5000 + frame, ""};
    f.regions = regions;
    const client::QueryAnswer got = c.Query(d, {}, kTimeout, f);
    DeciderQuery q;
    q.descriptor = d;
    q.regions = regions;
    q.source = source;
    q.frame = frame;
    q.stamp_ns = 5000 + frame;
    q.params.k = 10;  // the matcher's --top-k default
    const DeciderAnswer want = decider.Decide(q);
    EXPECT_EQ(got.matches.size(), std::min<size_t>(10, want.matches.size()));
    for (size_t r = 0; r < got.matches.size() && r < want.matches.size(); ++r) {
      SCOPED_TRACE("rank " + std::to_string(r));
      EXPECT_EQ(got.matches[r].reference_id, want.matches[r].id);
      EXPECT_EQ(got.matches[r].score, want.matches[r].score);
      EXPECT_EQ(got.matches[r].cosine, want.matches[r].cosine);
      EXPECT_EQ(got.matches[r].inliers, static_cast<uint32_t>(std::max(0, want.matches[r].inliers)));
    }
    EXPECT_EQ(got.margin, want.margin);
    EXPECT_EQ(got.reranked, want.reranked);
    EXPECT_EQ(got.decided_on, ToString(want.decided_on));
    EXPECT_EQ(got.decision_value, want.decision_value);
    EXPECT_EQ(got.threshold, want.threshold);
    EXPECT_EQ(got.known_place, want.known_place);
    EXPECT_EQ(got.sequence_valid, want.sequence.valid);
    EXPECT_EQ(got.sequence_length, static_cast<uint32_t>(want.sequence.length));
    if (want.sequence.valid) {
      EXPECT_EQ(got.sequence_reference_id, want.sequence_reference_id);
      EXPECT_EQ(got.sequence_reference_source, want.sequence.best.source);
      EXPECT_EQ(got.sequence_reference_frame, want.sequence.best.frame);
      EXPECT_EQ(got.sequence_score, want.sequence.best.score);
      EXPECT_EQ(got.sequence_margin, want.sequence.margin);
    }
    return got;
  }

  // Six frames of "map" (frame 5 enrolled without a signature, as an old client would) and two of
  // "other"; map frame 2's regions are the query's 4 codes, three of them one row lower and one six
  // rows lower: 3 inliers at the default tolerance of 2 cells.
  std::vector<Reference> References(std::mt19937& rng) const {
    std::vector<Reference> refs;
    for (int f = 0; f < 6; ++f)
      refs.push_back(
          {"map", f, RandomDescriptor(vocabulary_.V, vocabulary_.K, 6, rng),
           f == 5 ? RegionSignature{} : Signature({0x03, 0x0c, 0x30, 0xc0}, {static_cast<uint8_t>(f), 9, 20, 31})});
    refs[2].regions = Signature({0x01, 0x02, 0x04, 0x08}, {1, 3, 5, 12});
    for (int f = 0; f < 2; ++f)
      refs.push_back({"other", f, RandomDescriptor(vocabulary_.V, vocabulary_.K, 6, rng),
                      Signature({0x01, 0x30, 0x0c, 0x80}, {40, static_cast<uint8_t>(50 + f), 60, 70})});
    return refs;
  }

  static RegionSignature QuerySignature() { return Signature({0x01, 0x02, 0x04, 0x08}, {0, 2, 4, 6}); }

  std::unique_ptr<ReferenceDatabase> library_;
};

TEST_F(MatcherDecisionTest, ReRankedScoresAndMarginEqualTheLibrarysDecider) {
  StartMatcher();  // the defaults: --rerank 10, tolerance 2, weight 1, window 3, --sequence 10, margin
  auto c = Connect();
  std::mt19937 rng(1201);
  const std::vector<Reference> refs = References(rng);
  EnrolBoth(*c, refs);
  DeciderOptions o;
  o.sequence = true;  // as the matcher: L = 10
  QueryDecider decider(*library_, o);

  const client::QueryAnswer a =
      QueryBoth(*c, decider, Perturbed(refs[2].descriptor, 0.02f, rng), QuerySignature(), "robot", 0);
  ASSERT_FALSE(a.matches.empty());
  // By hand: map frame 2 has 3 of the query's 4 regions at the consensus shift (-1 row): final =
  // cosine + 1 * 3 / 4.
  const client::MatchInfo& best = a.matches.front();
  EXPECT_EQ(best.reference_id, 3u);
  EXPECT_EQ(best.inliers, 3u);
  EXPECT_FLOAT_EQ(best.score, best.cosine + 0.75f);
  EXPECT_TRUE(a.reranked);
  EXPECT_EQ(a.decided_on, "margin");
  EXPECT_FLOAT_EQ(a.threshold, 0.0852f);
  // Map frame 5 has no signature: ranked by its cosine, and the log says so.
  bool saw_frame_5 = false;
  for (const client::MatchInfo& m : a.matches)
    if (m.source == "map" && m.frame == 5) {
      saw_frame_5 = true;
      EXPECT_EQ(m.score, m.cosine);
      EXPECT_EQ(m.inliers, 0u);
    }
  EXPECT_TRUE(saw_frame_5) << "all 8 references are in the decision list of 10";
  // A query without a signature: cosine scores, the margin over them.
  const client::QueryAnswer plain =
      QueryBoth(*c, decider, Perturbed(refs[4].descriptor, 0.02f, rng), RegionSignature{}, "robot", 1);
  EXPECT_FALSE(plain.reranked);
  for (const client::MatchInfo& m : plain.matches) EXPECT_EQ(m.score, m.cosine);
  EXPECT_NE(MatcherLog().find("re-ranking unavailable for 1 of the 8 references"), std::string::npos) << MatcherLog();
}

TEST_F(MatcherDecisionTest, AFrameGapRestartsTheSourcesSequence) {
  StartMatcher({"--sequence", "3", "--sequence-max-gap", "5"});
  auto c = Connect();
  std::mt19937 rng(1202);
  const std::vector<Reference> refs = References(rng);
  EnrolBoth(*c, refs);
  DeciderOptions o;
  o.sequence = true;
  o.sequence_options.length = 3;
  QueryDecider decider(*library_, o);
  // Frames 0..3 fill the sequence to L = 3; frame 10 is 7 after 3 (> 5): it restarts; 11 follows it.
  const std::vector<int64_t> frames{0, 1, 2, 3, 10, 11};
  const std::vector<uint32_t> lengths{1, 2, 3, 3, 1, 2};
  for (size_t i = 0; i < frames.size(); ++i) {
    SCOPED_TRACE("frame " + std::to_string(frames[i]));
    const int64_t f = frames[i];
    const client::QueryAnswer a = QueryBoth(
        *c, decider, Perturbed(refs[static_cast<size_t>(f % 5)].descriptor, 0.02f, rng), QuerySignature(), "robot", f);
    EXPECT_TRUE(a.sequence_valid);
    EXPECT_EQ(a.sequence_length, lengths[i]);
  }
  // Another source has a sequence of its own.
  const client::QueryAnswer other =
      QueryBoth(*c, decider, Perturbed(refs[1].descriptor, 0.02f, rng), QuerySignature(), "robot-2", 12);
  EXPECT_EQ(other.sequence_length, 1u);
}

}  // namespace
}  // namespace vpr::matcher_testing
