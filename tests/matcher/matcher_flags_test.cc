// vpr-matcher's command line (matcher/matcher_flags.h) parsed in process: every flag lands in its
// MatcherOptions field, defaults are the struct's, bad values are usage errors naming the flag.
#include "matcher_flags.h"

#include <gtest/gtest.h>

#include "testing/command_line_testing.h"
#include "testing/test_support.h"

namespace vpr::matcher {
namespace {

class MatcherFlags : public ::testing::Test {
 protected:
  void SetUp() override { vocab_ = dir_.Write("v.vocab", "not read while parsing"); }
  MatcherOptions Parse(std::vector<std::string> args) {
    return vpr::testing::ParseFlags("vpr-matcher", &AddMatcherFlags, std::move(args));
  }
  std::string Error(std::vector<std::string> args) {
    return vpr::testing::UsageErrorOf([&] { Parse(std::move(args)); });
  }
  vpr::testing::TempDir dir_;
  std::string vocab_;
};

TEST_F(MatcherFlags, EveryFlagLandsInItsField) {
  const MatcherOptions o = Parse({"--vocab",
                                  vocab_,
                                  "--database",
                                  dir_.File("refs.vprdb"),
                                  "--domain",
                                  "17",
                                  "--dds-profile",
                                  "lan",
                                  "--id",
                                  "m7",
                                  "--top-k",
                                  "5",
                                  "--threshold",
                                  "0.25",
                                  "--status-period-ms",
                                  "500",
                                  "--threads",
                                  "3",
                                  "--search-threads",
                                  "0",
                                  "--half-precision",
                                  "--latency-window",
                                  "50",
                                  "--shards",
                                  "3",
                                  "--shard-index",
                                  "2"});
  EXPECT_EQ(o.vocabulary_path, vocab_);
  EXPECT_EQ(o.database_path, dir_.File("refs.vprdb"));
  EXPECT_EQ(o.dds.domain, 17);
  EXPECT_EQ(o.dds.profile, "lan");
  EXPECT_EQ(o.matcher_id, "m7");
  EXPECT_EQ(o.top_k, 5);
  // Sharded: decides on the re-ranked score (no margin, no sequences), at the threshold given.
  EXPECT_EQ(o.decision.decide_on, DecisionVariable::kReranked);
  EXPECT_FLOAT_EQ(o.decision.threshold, 0.25f);
  EXPECT_FALSE(o.decision.sequence);
  EXPECT_EQ(o.status_period_ms, 500);
  EXPECT_EQ(o.threads, 3);
  EXPECT_EQ(o.search_threads, 0);
  EXPECT_TRUE(o.half_precision);
  EXPECT_EQ(o.latency_window, 50);
  EXPECT_EQ(o.shard.count, 3u);
  EXPECT_EQ(o.shard.index, 2u);
}

TEST_F(MatcherFlags, DefaultsAreTheStructs) {
  const MatcherOptions o = Parse({"--vocab", vocab_});
  const MatcherOptions d;
  EXPECT_EQ(o.top_k, d.top_k);
  EXPECT_EQ(o.threads, d.threads);
  EXPECT_EQ(o.matcher_id, d.matcher_id);
  EXPECT_EQ(o.dds.profile, d.dds.profile);
  EXPECT_FALSE(o.half_precision);
  EXPECT_FALSE(Parse({"--vocab", vocab_, "--half-precision=false"}).half_precision);
}

TEST_F(MatcherFlags, DecisionFlagsLandInTheDeciderOptions) {
  const MatcherOptions o = Parse({"--vocab", vocab_, "--rerank", "7", "--rerank-tolerance", "1.5", "--rerank-weight",
                                  "0.5", "--margin-window", "4", "--sequence", "6", "--sequence-speeds", "0.5:2:0.25",
                                  "--sequence-max-gap", "9", "--decide-on", "sequence-margin"});
  EXPECT_TRUE(o.decision.single.rerank);
  EXPECT_EQ(o.decision.single.candidates, 7);
  EXPECT_FLOAT_EQ(o.decision.single.tolerance, 1.5f);
  EXPECT_FLOAT_EQ(o.decision.single.weight, 0.5f);
  EXPECT_EQ(o.decision.single.margin.window, 4);
  EXPECT_TRUE(o.decision.sequence);
  EXPECT_EQ(o.decision.sequence_options.length, 6);
  EXPECT_FLOAT_EQ(o.decision.sequence_options.min_speed, 0.5f);
  EXPECT_FLOAT_EQ(o.decision.sequence_options.max_speed, 2.0f);
  EXPECT_FLOAT_EQ(o.decision.sequence_options.speed_step, 0.25f);
  EXPECT_EQ(o.decision.sequence_options.max_frame_gap, 9);
  EXPECT_EQ(o.decision.sequence_options.margin_window, 4);
  EXPECT_EQ(o.decision.decide_on, DecisionVariable::kSequenceMargin);
  EXPECT_FLOAT_EQ(o.decision.threshold, 0.0204f);  // docs/results.md's sequence-margin at precision 0.99
  // Unsharded defaults: re-rank the 10 best, sequences of 10, decide on the margin at 0.0852.
  const MatcherOptions d = Parse({"--vocab", vocab_});
  EXPECT_TRUE(d.decision.single.rerank);
  EXPECT_EQ(d.decision.single.candidates, 10);
  EXPECT_TRUE(d.decision.sequence);
  EXPECT_EQ(d.decision.sequence_options.length, 10);
  EXPECT_EQ(d.decision.decide_on, DecisionVariable::kMargin);
  EXPECT_FLOAT_EQ(d.decision.threshold, 0.0852f);
  EXPECT_FALSE(Parse({"--vocab", vocab_, "--rerank", "0"}).decision.single.rerank);
}

TEST_F(MatcherFlags, BadDecisionFlagsAreUsageErrors) {
  EXPECT_EQ(Error({"--vocab", vocab_, "--rerank", "-1"}), "--rerank must be >= 0 (0 = off), got -1");
  EXPECT_EQ(Error({"--vocab", vocab_, "--sequence-max-gap", "0"}), "--sequence-max-gap must be >= 1 frames, got 0");
  EXPECT_EQ(Error({"--vocab", vocab_, "--sequence", "0", "--decide-on", "sequence"}),
            "--decide-on sequence needs sequence matching (--sequence L >= 1, unsharded)");
  EXPECT_NE(Error({"--vocab", vocab_, "--shards", "2", "--sequence", "5"}).find("needs an unsharded matcher"),
            std::string::npos);
  EXPECT_NE(Error({"--vocab", vocab_, "--decide-on", "best"}).find("--decide-on"), std::string::npos);
}

TEST_F(MatcherFlags, BadUsageNamesTheFlag) {
  EXPECT_EQ(Error({"--vocab", vocab_, "--half-precison"}),
            "unknown option --half-precison (did you mean --half-precision?)");
  EXPECT_EQ(Error({"--vocab", vocab_, "--domain", "250"}), "--domain: 250 is outside 0..232");
  EXPECT_EQ(Error({"--vocab", vocab_, "--top-k", "0"}), "--top-k: 0 is outside 1..1000");
  EXPECT_EQ(Error({"--vocab", vocab_, "--shards", "3", "--shard-index", "3"}),
            "--shard-index must be in [0, --shards) = [0, 3), got 3");
  EXPECT_EQ(Error({"--vocab", vocab_, "--database", "/nonexistent/dir/refs.vprdb"}),
            "--database: folder '/nonexistent/dir' does not exist");
  EXPECT_EQ(Error({"--vocab", dir_.File("none.vocab")}), "--vocab: file '" + dir_.File("none.vocab") + "' not found");
  EXPECT_EQ(Error({"--domain", "3"}), "missing required flag --vocab");
  EXPECT_EQ(Error({"--vocab", vocab_, "--threads", "0"}), "--threads must be in [1, 256], got 0");
}

}  // namespace
}  // namespace vpr::matcher
