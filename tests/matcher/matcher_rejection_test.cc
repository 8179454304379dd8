// Malformed requests sent to the real vpr-matcher process: each refused with ANSWER_ERROR and a
// reason, logged, counted, and the matcher still answering afterwards with its database unchanged.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

#include "matcher_fixture.h"

namespace vpr::matcher_testing {
namespace {

struct Malformation {
  std::string name;
  std::function<void(vpr_msgs::msg::Descriptor&)> apply;
  std::string reason_part;  // what the matcher's reason must say
};

std::vector<Malformation> Malformations() {
  return {
      {"wrong vocabulary id", [](vpr_msgs::msg::Descriptor& m) { m.vocabulary_id("deadbeef"); }, "vocabulary 'deadbeef'"},
      {"wrong V", [](vpr_msgs::msg::Descriptor& m) { m.num_words(33); }, "V=33"},
      {"wrong K", [](vpr_msgs::msg::Descriptor& m) { m.dim(7); }, "K=7"},
      {"unsorted words", [](vpr_msgs::msg::Descriptor& m) { std::swap(m.words()[0], m.words()[1]); }, "not sorted"},
      {"duplicate words", [](vpr_msgs::msg::Descriptor& m) { m.words()[1] = m.words()[0]; }, "duplicate word id"},
      {"word out of range", [](vpr_msgs::msg::Descriptor& m) { m.words().back() = 32; }, "out of range"},
      {"negative word", [](vpr_msgs::msg::Descriptor& m) { m.words()[0] = -1; }, "out of range"},
      {"NaN value", [](vpr_msgs::msg::Descriptor& m) { m.values()[3] = std::nanf(""); }, "non-finite"},
      {"infinite value",
       [](vpr_msgs::msg::Descriptor& m) { m.values()[0] = std::numeric_limits<float>::infinity(); }, "non-finite"},
      {"missing value", [](vpr_msgs::msg::Descriptor& m) { m.values().pop_back(); }, "values for"},
      {"extra value", [](vpr_msgs::msg::Descriptor& m) { m.values().push_back(0.5f); }, "values for"},
      {"unknown role", [](vpr_msgs::msg::Descriptor& m) { m.kind(7); }, "unknown kind 7"},
  };
}

class MatcherRejectionTest : public MatcherFixture {};

TEST_F(MatcherRejectionTest, RefusesMalformedDescriptorsAndKeepsAnswering) {
  StartMatcher();
  auto c = Connect();
  std::mt19937 rng(11);
  std::map<ReferenceId, VladDescriptor> references;
  std::map<ReferenceId, Enrolled> enrolled;
  for (int i = 0; i < 6; ++i) {
    const VladDescriptor d = RandomDescriptor(vocabulary_.V, vocabulary_.K, 5, rng);
    const ReferenceId id = c->Enrol(d, "good", i, 0, "", kTimeout);
    references[id] = d;
    enrolled[id] = {"good", i, ""};
  }
  const VladDescriptor probe = Perturbed(references.at(2), 0.02f, rng);
  client::QueryOptions k3;
  k3.k = 3;
  const std::vector<ExpectedMatch> expected = ExpectedTopK(probe, references, 3);
  ExpectMatches(c->Query(probe, k3, kTimeout), expected, enrolled);

  int refused = 0;
  for (const Malformation& bad : Malformations()) {
    for (const bool as_query : {false, true}) {
      SCOPED_TRACE(bad.name + (as_query ? " (query)" : " (enrolment)"));
      const VladDescriptor d = RandomDescriptor(vocabulary_.V, vocabulary_.K, 4, rng);
      const int64_t frame = 1000 + refused;
      vpr_msgs::msg::Descriptor m = as_query ? client::QueryMessage(d, vocabulary_.id, k3, {"bad-cam", frame, 0, ""})
                                        : client::EnrolmentMessage(d, vocabulary_.id, {"bad-cam", frame, 0, ""});
      bad.apply(m);
      const vpr_msgs::msg::Answer a = c->WaitAnswer(c->SendDescriptor(m, kTimeout), kTimeout);
      ++refused;
      EXPECT_EQ(a.kind(), vpr_msgs::msg::ANSWER_ERROR);
      EXPECT_NE(a.error().find(bad.reason_part), std::string::npos) << "reason: " << a.error();
      EXPECT_EQ(a.reference_id(), 0u);
      EXPECT_TRUE(a.matches().empty());
      EXPECT_EQ(a.database_size(), 6u);
      // The synchronous calls turn it into a vpr::Error carrying the reason.
      EXPECT_VPR_ERROR(client::CheckAnswer(a, vpr_msgs::msg::ANSWER_ENROLLED), "refused", bad.reason_part);
    }
  }
  // Still answering, and exactly as before.
  const client::QueryAnswer after = c->Query(probe, k3, kTimeout);
  ExpectMatches(after, expected, enrolled);
  EXPECT_EQ(after.database_size, 6u);
  EXPECT_EQ(c->Enrol(RandomDescriptor(vocabulary_.V, vocabulary_.K, 5, rng), "good", 6, 0, "", kTimeout), 7u)
      << "a refused enrolment consumed a reference id";

  const vpr_msgs::msg::MatcherStatus s = c->WaitForStatus(
      [&](const vpr_msgs::msg::MatcherStatus& m) { return m.rejected() == static_cast<uint64_t>(refused); }, kTimeout);
  EXPECT_EQ(s.enrolments(), 7u);
  EXPECT_EQ(s.database_size(), 7u);
  // A log line per refusal naming the source, frame and client; each malformation was sent twice
  // (enrolment, query) with the same reason, and the repeat within 10 s is only counted: written at
  // the clean stop as one line with the count.
  std::string log = MatcherLog();
  const std::string client = " from client '" + c->client_id() + "'";
  EXPECT_NE(log.find("rejected source 'bad-cam' frame 1000" + client), std::string::npos) << log;
  EXPECT_EQ(log.find("rejected source 'bad-cam' frame 1001" + client), std::string::npos) << log;
  EXPECT_NE(log.find("rejected source 'bad-cam' frame " + std::to_string(1000 + refused - 2) + client),
            std::string::npos)
      << log;
  EXPECT_EQ(matcher_->Terminate(), 0);
  log = MatcherLog();
  EXPECT_NE(log.find("rejected source 'bad-cam' frame 1001" + client), std::string::npos) << log;
  EXPECT_NE(log.find("frame " + std::to_string(1000 + refused - 1) + client), std::string::npos) << log;
  EXPECT_NE(log.find("(repeated 1 time in the last "), std::string::npos) << log;
}

TEST_F(MatcherRejectionTest, RefusesUnknownCommandsAndSaveWithoutDatabase) {
  StartMatcher();
  auto c = Connect();
  c->Command("ping", kTimeout);
  EXPECT_VPR_ERROR(c->Command("explode", kTimeout), "unknown command 'explode'", "save, ping");
  EXPECT_VPR_ERROR(c->Command("save", kTimeout), "--database");
  c->Command("ping", kTimeout);
  // The unknown command is a refusal; a save that cannot be done is not the request's fault.
  const vpr_msgs::msg::MatcherStatus s =
      c->WaitForStatus([](const vpr_msgs::msg::MatcherStatus& m) { return m.rejected() >= 1; }, kTimeout);
  EXPECT_EQ(s.rejected(), 1u);
  EXPECT_NE(MatcherLog().find("unknown command 'explode'"), std::string::npos);
}

}  // namespace
}  // namespace vpr::matcher_testing
