// The real vpr-matcher secured (--security with a matcher certificate of make_credentials.sh) serves
// each role's clients over the wire's topics (idl/dds/topics.h) with only that role's grants: a mapper
// enrols and queries, a localiser queries and cannot enrol, an admin saves, and an observer reads the
// status (vpr status, no answers reader) with the unsecured participant the matcher refused counted.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "dds/participant.h"
#include "io/vocabulary_file.h"
#include "matcher_client.h"
#include "security_testing.h"
#include "testing/dds_domain.h"
#include "testing/test_support.h"

namespace vpr::security_testing {
namespace {

constexpr int kV = 32, kK = 8;
constexpr Millis kRequestTimeout{20000};

// Unit-norm descriptor on `words` (sorted), values from `seed`.
VladDescriptor Descriptor(const std::vector<WordId>& words, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> normal;
  VladDescriptor d;
  d.V = kV;
  d.K = kK;
  d.words = words;
  d.values.resize(words.size() * kK);
  double sq = 0;
  for (float& v : d.values) {
    v = normal(rng);
    sq += double{v} * v;
  }
  for (float& v : d.values) v = static_cast<float>(v / std::sqrt(sq));
  return d;
}

class SecuredMatcher : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!HaveOpenssl()) GTEST_SKIP() << "openssl not found (Debian: openssl)";
    ASSERT_TRUE(Deployments::Get().ok());
    std::mt19937 rng(5);
    std::normal_distribution<float> normal;
    std::vector<float> centroids(kV * kK);
    for (float& c : centroids) c = normal(rng);
    Vocabulary v(VocabularyInfo{"synthetic", "none", 4, 1.f}, kV, kK, std::move(centroids));
    vocab_ = tmp_ / "test.vocab";
    WriteVocabulary(vocab_, v);
    vocabulary_id_ = v.id();  // the written file's CRC
    domain_ = vpr::testing::ClaimTestDomain();
    matcher_ = std::make_unique<vpr::testing::ChildProcess>(
        VPR_MATCHER_EXE,
        std::vector<std::string>{"--vocab", vocab_, "--domain", std::to_string(domain_), "--id", "secured-matcher",
                                 "--database", tmp_ / "db.vdb", "--status-period-ms", "100", "--security",
                                 Deployments::Get().Participant("main", "m1")});
  }

  client::ClientOptions Options(const std::string& participant, std::vector<client::RequestTopic> topics) const {
    client::ClientOptions o;
    o.dds.domain = domain_;
    o.dds.security_dir = Deployments::Get().Participant("main", participant);
    o.vocabulary_id = vocabulary_id_;
    o.name = "security-test-" + participant;
    o.topics = std::move(topics);
    return o;
  }

  std::string MatcherOutput() const { return matcher_ ? matcher_->Output() : ""; }

  TempDir tmp_;
  std::string vocab_, vocabulary_id_;
  int domain_ = 0;
  std::unique_ptr<vpr::testing::ChildProcess> matcher_;
};

TEST_F(SecuredMatcher, ServesEachRoleWithItsOwnGrantsOnly) {
  using client::RequestTopic;
  const VladDescriptor a = Descriptor({1, 4, 9}, 1), b = Descriptor({2, 5, 30}, 2);
  ReferenceId id_a = 0;
  {
    client::MatcherClient mapper(Options("robot1", {RequestTopic::kEnrolments, RequestTopic::kQueries}));
    ASSERT_TRUE(mapper.WaitForMatcher(kRequestTimeout)) << MatcherOutput();
    id_a = mapper.Enrol(a, "cam0", 1, 1000, "{\"x\":1}", kRequestTimeout);
    const ReferenceId id_b = mapper.Enrol(b, "cam0", 2, 2000, "", kRequestTimeout);
    EXPECT_NE(id_a, id_b);
    // A retry of the first enrolment (same source and frame: the same idempotency key) is the same reference.
    EXPECT_EQ(mapper.Enrol(a, "cam0", 1, 1000, "{\"x\":1}", kRequestTimeout), id_a);
    const client::QueryAnswer found = mapper.Query(a, {}, kRequestTimeout);
    ASSERT_FALSE(found.matches.empty());
    EXPECT_EQ(found.matches[0].reference_id, id_a);
    EXPECT_NEAR(found.matches[0].score, 1.0, 1e-5);  // the unit vector against itself
    EXPECT_EQ(found.matches[0].metadata, "{\"x\":1}");
  }
  {
    client::MatcherClient localiser(Options("loc1", {RequestTopic::kQueries}));
    ASSERT_TRUE(localiser.WaitForMatcher(kRequestTimeout)) << MatcherOutput();
    const client::QueryAnswer found = localiser.Query(b, {}, kRequestTimeout);
    ASSERT_FALSE(found.matches.empty());
    EXPECT_NEAR(found.matches[0].score, 1.0, 1e-5);
    EXPECT_EQ(found.matches[0].frame, 2);
    // Its permissions grant no writer on enrolments: the request fails naming the topic and the grant.
    const std::string error =
        vpr::testing::ErrorMessage([&] { localiser.Enrol(a, "cam1", 1, 0, "", kRequestTimeout); });
    EXPECT_TRUE(vpr::testing::Contains(error, "cannot create a writer on 'rt/vpr/enrolments'")) << error;
    EXPECT_TRUE(vpr::testing::Contains(error, "permissions.p7s")) << error;
  }
  {
    client::MatcherClient admin(Options("adm1", {RequestTopic::kCommands}));
    ASSERT_TRUE(admin.WaitForMatcher(kRequestTimeout)) << MatcherOutput();
    admin.Command("save", kRequestTimeout);
    EXPECT_TRUE(fs::exists(tmp_ / "db.vdb"));
  }
  // An unsecured participant on the domain: the matcher refuses it at once and counts it.
  dds::DdsOptions unsecured;
  unsecured.domain = domain_;
  unsecured.security_dir = "none";
  dds::Participant intruder(unsecured, "security-test-unsecured");
  {
    client::ClientOptions o = Options("obs1", {});
    o.answers = false;
    o.extractor_status = true;
    client::MatcherClient observer(o);
    const vpr_msgs::msg::MatcherStatus s = observer.WaitForStatus(
        [](const vpr_msgs::msg::MatcherStatus& m) { return m.refused_participants() >= 1; }, kRequestTimeout);
    EXPECT_EQ(s.matcher_id(), "secured-matcher");
    EXPECT_EQ(s.database_size(), 2u);
    EXPECT_EQ(s.enrolments(), 2u);
    EXPECT_EQ(s.duplicates(), 1u);
    EXPECT_EQ(s.queries(), 2u);
    EXPECT_TRUE(observer.extractor_status_refused().empty()) << observer.extractor_status_refused();
    const std::string error = vpr::testing::ErrorMessage([&] { observer.Query(a, {}, kRequestTimeout); });
    EXPECT_TRUE(vpr::testing::Contains(error, "reads no answers")) << error;
  }
  // vpr status as an observer, and as a mapper (whose grants leave out extractor_status).
  for (const std::string who : {"obs1", "robot1"}) {
    vpr::testing::ChildProcess status(
        VPR_CLI_EXE, {"status", "--domain", std::to_string(domain_), "--security",
                      Deployments::Get().Participant("main", who), "--timeout-ms", "20000", "--listen-ms", "200"});
    EXPECT_EQ(status.WaitExit(Millis(60000)), 0) << who << ":\n" << status.Output();
    EXPECT_TRUE(vpr::testing::Contains(status.Output(), "matcher secured-matcher shard 0 of 1 participant "))
        << status.Output();
    EXPECT_EQ(vpr::testing::Contains(status.Output(), "extractors: not read, these credentials do not grant"),
              who == "robot1")
        << who << ":\n" << status.Output();
  }
  EXPECT_EQ(matcher_->Interrupt(), 0) << MatcherOutput();
}

}  // namespace
}  // namespace vpr::security_testing
