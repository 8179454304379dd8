// vpr-matcher --metrics-port: the real executable, scraped over HTTP after a known sequence of
// requests; every value asserted is the count of what the test itself sent, or read from the
// database's files on disk.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <random>

#include "matcher_fixture.h"
#include "testing/hand_signature.h"
#include "testing/metrics_scrape.h"
#include "util/build_info.h"

#ifndef VPR_CLI_EXE
#error "VPR_CLI_EXE (the path of vpr) must be defined by the build"
#endif

namespace vpr::matcher_testing {
namespace {

using vpr::testing::FreePort;
using vpr::testing::ParseSamples;
using vpr::testing::Scraped;

class MatcherMetricsTest : public MatcherFixture {};

TEST_F(MatcherMetricsTest, CountsWhatItWasSent) {
  const int port = FreePort();
  StartMatcher({"--metrics-port", std::to_string(port)});
  auto client = Connect();
  std::mt19937 rng(3);
  const VladDescriptor a = RandomDescriptor(vocabulary_.V, vocabulary_.K, 5, rng);
  const VladDescriptor b = RandomDescriptor(vocabulary_.V, vocabulary_.K, 5, rng);
  client->Enrol(a, "cam", 0, 0, "", kTimeout);
  client->Enrol(b, "cam", 1, 0, "", kTimeout);
  EXPECT_EQ(client->Query(a, {}, kTimeout).matches.at(0).score, Score(a, a));
  // Two refusals of known reasons: another vocabulary, an unknown command.
  client::MatcherClient other(ClientOptions("deadbeef"));
  ASSERT_TRUE(other.WaitForMatcher(kTimeout));
  EXPECT_THROW(other.Enrol(a, "cam", 2, 0, "", kTimeout), Error);
  EXPECT_THROW(client->Command("no_such_command", kTimeout), Error);

  const std::string m = "matcher=" + matcher_id_;
  // The five answers the client got are counted once written: wait for the total, then check the split.
  const std::string response = vpr::testing::ScrapeWhen(port, [&](const Scraped& now) {
                                 return now.Sum("vpr_matcher_answers_total", {"outcome=enrolled"}) +
                                            now.Sum("vpr_matcher_answers_total", {"outcome=matches"}) +
                                            now.Sum("vpr_matcher_answers_total", {"outcome=error"}) >=
                                        5;
                               }).text();
  ASSERT_NE(response.find("200 OK"), std::string::npos) << response << "\nmatcher log:\n" << MatcherLog();
  const std::map<std::string, double> s = ParseSamples(response);
  auto at = [&](const std::string& key) {
    const auto it = s.find(key);
    EXPECT_NE(it, s.end()) << key << " not in\n" << response;
    return it == s.end() ? -1.0 : it->second;
  };
  EXPECT_EQ(at("vpr_matcher_answers_total{" + m + ",outcome=enrolled}"), 2);
  EXPECT_EQ(at("vpr_matcher_answers_total{" + m + ",outcome=matches}"), 1);
  EXPECT_EQ(at("vpr_matcher_answers_total{" + m + ",outcome=error}"), 2);
  EXPECT_EQ(at("vpr_matcher_rejections_total{" + m + ",reason=vocabulary}"), 1);
  EXPECT_EQ(at("vpr_matcher_rejections_total{" + m + ",reason=command}"), 1);
  EXPECT_EQ(at("vpr_matcher_database_references{" + m + "}"), 2);
  EXPECT_EQ(at("vpr_matcher_answer_latency_seconds_count{" + m + ",outcome=enrolled}"), 2);
  EXPECT_EQ(at("vpr_matcher_answer_latency_seconds_bucket{le=+Inf," + m + ",outcome=enrolled}"), 2);
  // Every answer took under 10 s (the largest finite bucket), and some time at all.
  EXPECT_EQ(at("vpr_matcher_answer_latency_seconds_bucket{le=10," + m + ",outcome=matches}"), 1);
  EXPECT_GT(at("vpr_matcher_answer_latency_seconds_sum{" + m + ",outcome=matches}"), 0);
  EXPECT_EQ(matcher_->Terminate(), 0) << MatcherLog();
}

TEST_F(MatcherMetricsTest, DatabaseJournalAndCheckpointMatchWhatWasStoredAndTheFiles) {
  const int port = FreePort();
  const std::string database = dir_.File("refs.vprdb");
  const std::string journal = database + ".journal";
  StartMatcher({"--metrics-port", std::to_string(port), "--database", database});
  auto client = Connect();
  std::mt19937 rng(5);
  // Three references of 3, 5 and 7 words; the second with a region signature of 5 regions, each a
  // 4-byte box and a 64-byte code (512 bits): 5 * (4 + 64) = 340 bytes.
  std::vector<VladDescriptor> sent;
  for (int i = 0; i < 3; ++i) {
    sent.push_back(RandomDescriptor(vocabulary_.V, vocabulary_.K, 3 + 2 * i, rng));
    client::ReferenceFields fields;
    fields.source = "cam";
    fields.frame = i;
    if (i == 1) fields.regions = vpr::testing::HandReference();
    client->Enrol(sent.back(), fields, kTimeout);
  }
  // A retry of frame 0: answered with the stored id, nothing journalled or added.
  client->Enrol(sent[0], "cam", 0, 0, "", kTimeout);

  const std::string m = "matcher=" + matcher_id_;
  const Scraped before = vpr::testing::ScrapeWhen(
      port, [&](const Scraped& now) { return now.Sum("vpr_matcher_answers_total", {"outcome=enrolled"}) >= 4; });
  ASSERT_TRUE(before.ok()) << before.text() << "\nmatcher log:\n" << MatcherLog();
  EXPECT_EQ(before.at("vpr_matcher_database_references{" + m + "}"), 3);
  // (3 + 5 + 7) words of K float32 values.
  EXPECT_EQ(before.at("vpr_matcher_database_bytes{" + m + ",part=values}"), 15.0 * vocabulary_.K * 4);
  EXPECT_EQ(before.at("vpr_matcher_database_bytes{" + m + ",part=signatures}"), 340);
  EXPECT_GT(before.at("vpr_matcher_database_bytes{" + m + ",part=total}"), 15.0 * vocabulary_.K * 4 + 340);
  EXPECT_EQ(before.at("vpr_matcher_references_added_total{" + m + "}"), 3);
  EXPECT_EQ(before.at("vpr_matcher_enrolment_duplicates_total{" + m + "}"), 1);
  EXPECT_EQ(before.at("vpr_matcher_answers_total{" + m + ",outcome=enrolled}"), 4);
  EXPECT_EQ(before.at("vpr_matcher_journal_records{" + m + "}"), 3);
  EXPECT_EQ(before.at("vpr_matcher_journal_bytes{" + m + "}"), std::filesystem::file_size(journal));
  EXPECT_EQ(before.at("vpr_matcher_checkpoint_duration_seconds_count{" + m + ",trigger=requested}"), 0);
  EXPECT_EQ(before.at("vpr_matcher_checkpoint_failures_total{" + m + ",trigger=requested}"), 0);
  EXPECT_EQ(before.at("vpr_matcher_checkpoint_last_success_timestamp_seconds{" + m + "}"), 0);
  EXPECT_EQ(before.at("vpr_matcher_info{K=" + std::to_string(vocabulary_.K) + ",V=" + std::to_string(vocabulary_.V) +
                      "," + m + ",shard=0,shards=1,version=" + GetBuildInfo().version +
                      ",vocabulary=" + vocabulary_.id + "}"),
            1);

  // `vpr save`: one requested checkpoint; the journal starts again, holding only its header.
  const double asked = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  ChildProcess save(VPR_CLI_EXE, {"save", "--domain", std::to_string(domain_)}, dir_.File("vpr_save.log"));
  ASSERT_EQ(save.WaitExit(kTimeout * 2), std::optional<int>(0)) << save.Output();
  const Scraped after(port);
  EXPECT_EQ(after.at("vpr_matcher_checkpoint_duration_seconds_count{" + m + ",trigger=requested}"), 1);
  EXPECT_EQ(after.at("vpr_matcher_checkpoint_hold_seconds_count{" + m + ",trigger=requested}"), 1);
  EXPECT_EQ(after.at("vpr_matcher_checkpoint_duration_seconds_count{" + m + ",trigger=automatic}"), 0);
  EXPECT_LE(after.at("vpr_matcher_checkpoint_hold_seconds_sum{" + m + ",trigger=requested}"),
            after.at("vpr_matcher_checkpoint_duration_seconds_sum{" + m + ",trigger=requested}"));
  EXPECT_EQ(after.at("vpr_matcher_checkpoint_failures_total{" + m + ",trigger=requested}"), 0);
  EXPECT_EQ(after.at("vpr_matcher_checkpoint_last_failure_timestamp_seconds{" + m + "}"), 0);
  EXPECT_GE(after.at("vpr_matcher_checkpoint_last_success_timestamp_seconds{" + m + "}"), std::floor(asked));
  EXPECT_EQ(after.at("vpr_matcher_journal_records{" + m + "}"), 0);
  EXPECT_EQ(after.at("vpr_matcher_journal_bytes{" + m + "}"), std::filesystem::file_size(journal));
  EXPECT_LT(after.at("vpr_matcher_journal_bytes{" + m + "}"), before.at("vpr_matcher_journal_bytes{" + m + "}"));
  EXPECT_EQ(after.at("vpr_matcher_database_references{" + m + "}"), 3);
  EXPECT_EQ(matcher_->Terminate(), 0) << MatcherLog();
}

TEST_F(MatcherMetricsTest, InMemoryHasNoJournalMetrics) {
  const int port = FreePort();
  StartMatcher({"--metrics-port", std::to_string(port)});
  auto client = Connect();
  const Scraped s(port);
  ASSERT_TRUE(s.ok()) << s.text();
  EXPECT_EQ(s.at("vpr_matcher_database_references{matcher=" + matcher_id_ + "}"), 0);
  EXPECT_FALSE(s.has("vpr_matcher_journal_bytes{matcher=" + matcher_id_ + "}")) << s.text();
  EXPECT_EQ(matcher_->Terminate(), 0) << MatcherLog();
}

TEST_F(MatcherMetricsTest, APortInUseFailsTheStartNamingTheAddress) {
  const int port = FreePort();
  StartMatcher({"--metrics-port", std::to_string(port)});
  auto client = Connect();
  ChildProcess second(VPR_MATCHER_EXE,
                      {"--vocab", vocabulary_.path, "--domain", std::to_string(domain_), "--id", "second",
                       "--metrics-port", std::to_string(port)},
                      dir_.File("second.log"));
  EXPECT_EQ(second.WaitExit(kTimeout), std::optional<int>(1)) << second.Output();
  EXPECT_NE(second.Output().find("cannot serve metrics on 127.0.0.1:" + std::to_string(port) +
                                 " (--metrics-port, --metrics-bind)"),
            std::string::npos)
      << second.Output();
  EXPECT_TRUE(Scraped(port).ok());  // the first one still serves
  EXPECT_EQ(matcher_->Terminate(), 0) << MatcherLog();
}

TEST_F(MatcherMetricsTest, OffByDefaultAndBadPortNamed) {
  StartMatcher();
  auto client = Connect();
  EXPECT_EQ(MatcherLog().find("metrics on"), std::string::npos) << MatcherLog();
  EXPECT_EQ(matcher_->Terminate(), 0);
  StartMatcher({"--metrics-port", "70000"}, "bad_port.log");
  const std::optional<int> code = matcher_->WaitExit(kTimeout);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 2);  // refused while parsing (matcher_flags.cc)
  EXPECT_NE(MatcherLog().find("--metrics-port: 70000 is outside 0..65535"), std::string::npos) << MatcherLog();
}

}  // namespace
}  // namespace vpr::matcher_testing
