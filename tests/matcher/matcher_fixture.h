// Fixture of the integration tests: the real vpr-matcher executable started as a child process on a
// domain of the test's own, a synthetic vocabulary, and MatcherClients talking to it over the
// loopback profile.
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "matcher_client.h"
#include "matcher_test_support.h"
#include "testing/child_process.h"
#include "testing/test_support.h"

#ifndef VPR_MATCHER_EXE
#error "VPR_MATCHER_EXE (the path of vpr-matcher) must be defined by the build"
#endif

namespace vpr::matcher_testing {

using client::Millis;
using vpr::testing::ChildProcess;

// Generous: a loaded CI machine may take seconds to discover; a healthy run answers in milliseconds.
constexpr Millis kTimeout{15000};

class MatcherFixture : public ::testing::Test {
 protected:
  void SetUp() override {
    vocabulary_ = WriteTestVocabulary(dir_.File("test.vocab"), 32, 8, 7);
    domain_ = TestDomain();
  }

  // Starts vpr-matcher with the test's vocabulary, domain and id, plus `extra` flags; its output goes
  // to `log_name` in the test's folder.
  ChildProcess& StartMatcher(const std::vector<std::string>& extra = {}, const std::string& log_name = "matcher.log") {
    std::vector<std::string> args{"--vocab", vocabulary_.path, "--domain", std::to_string(domain_), "--id",
                                  matcher_id_, "--status-period-ms", "100"};
    args.insert(args.end(), extra.begin(), extra.end());
    matcher_ = std::make_unique<ChildProcess>(VPR_MATCHER_EXE, args, dir_.File(log_name));
    return *matcher_;
  }

  client::ClientOptions ClientOptions(const std::string& vocabulary_id = "") const {
    client::ClientOptions o;
    o.dds.domain = domain_;
    o.vocabulary_id = vocabulary_id.empty() ? vocabulary_.id : vocabulary_id;
    o.name = "matcher-test";
    return o;
  }

  // A client on the loopback profile, matched with the running matcher.
  std::unique_ptr<client::MatcherClient> Connect() {
    auto c = std::make_unique<client::MatcherClient>(ClientOptions());
    EXPECT_TRUE(c->UsesProfileTransportsOnly()) << "the client participant did not load the loopback profile";
    EXPECT_TRUE(c->WaitForMatcher(kTimeout)) << "no matcher discovered on domain " << domain_ << "; matcher log:\n"
                                             << (matcher_ ? matcher_->Output() : "(not started)");
    return c;
  }

  std::string MatcherLog() const { return matcher_ ? matcher_->Output() : ""; }

  // A killed Fast DDS process leaves its shared-memory files behind; `fastdds shm clean` removes
  // those no live process holds. Only once every participant of the test is gone: a live one that
  // still maps a removed port would go on writing into it, unseen by a new participant that takes
  // over the port number.
  void CleanSharedMemoryOfTheDead() {
#ifdef VPR_FASTDDS_TOOL
    ChildProcess clean(VPR_FASTDDS_TOOL, {"shm", "clean"}, dir_.File("shm_clean.log"));
    EXPECT_EQ(clean.WaitExit(kTimeout), std::optional<int>(0)) << clean.Output();
#endif
  }

  vpr::testing::TempDir dir_;
  TestVocabulary vocabulary_;
  int domain_ = 0;
  std::string matcher_id_ = "test-matcher";
  std::unique_ptr<ChildProcess> matcher_;
};

// Expects `answer` to be exactly `expected` (ids, order, scores within 1e-5), with each match's
// source, frame and metadata as `describe(id)` says they were enrolled.
struct Enrolled {
  std::string source;
  int64_t frame = 0;
  std::string metadata;
};
inline void ExpectMatches(const client::QueryAnswer& answer, const std::vector<ExpectedMatch>& expected,
                          const std::map<ReferenceId, Enrolled>& enrolled) {
  ASSERT_EQ(answer.matches.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) {
    const client::MatchInfo& m = answer.matches[i];
    EXPECT_EQ(m.reference_id, expected[i].id) << "rank " << i;
    EXPECT_NEAR(m.score, expected[i].score, 1e-5) << "rank " << i;
    const auto it = enrolled.find(m.reference_id);
    ASSERT_NE(it, enrolled.end()) << "unknown reference id " << m.reference_id;
    EXPECT_EQ(m.source, it->second.source);
    EXPECT_EQ(m.frame, it->second.frame);
    EXPECT_EQ(m.metadata, it->second.metadata);
  }
}

}  // namespace vpr::matcher_testing
