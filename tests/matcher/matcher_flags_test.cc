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
  EXPECT_FLOAT_EQ(o.new_place_threshold, 0.25f);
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
