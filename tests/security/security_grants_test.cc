// Each role's grants (make_credentials.sh) on the wire-v2 topic names, enforced by Fast DDS's access
// control when a secured participant creates a writer or a reader: the expected table is wire-v2.md's
// role table written out by hand, every (role, topic, direction) of it. Type names do not matter to
// permissions, so today's message types stand in (MatcherStatus for extractor_status).
#include <gtest/gtest.h>

#include "AnswerPubSubTypes.h"
#include "CommandPubSubTypes.h"
#include "DescriptorPubSubTypes.h"
#include "MatcherStatusPubSubTypes.h"
#include "dds/participant.h"
#include "dds/qos.h"
#include "security_testing.h"
#include "testing/dds_domain.h"
#include "testing/test_support.h"

namespace vpr::security_testing {
namespace {

namespace fdds = eprosima::fastdds::dds;

enum Topic { kEnrolments, kQueries, kCommands, kAnswers, kMatcherStatus, kExtractorStatus, kTopicCount };
const char* const kTopicNames[] = {"enrolments", "queries", "commands", "answers", "matcher_status", "extractor_status"};

fdds::TypeSupport TypeOf(Topic t) {
  switch (t) {
    case kEnrolments:
    case kQueries: return fdds::TypeSupport(new vpr::msg::DescriptorPubSubType());
    case kCommands: return fdds::TypeSupport(new vpr::msg::CommandPubSubType());
    case kAnswers: return fdds::TypeSupport(new vpr::msg::AnswerPubSubType());
    default: return fdds::TypeSupport(new vpr::msg::MatcherStatusPubSubType());
  }
}

dds::DdsOptions Secured(int domain, const std::string& dir) {
  dds::DdsOptions o;
  o.domain = domain;
  o.security_dir = dir;
  return o;
}

// Whether `p` may create a writer (or reader) on `topic`: creation throws when access control refuses.
bool CanCreate(dds::Participant& p, const std::string& topic, fdds::TypeSupport type, bool writer) {
  fdds::Topic* t = p.GetTopic(topic, type);
  try {
    if (writer) p.CreateWriter(t, dds::ReliableWriterQos());
    else p.CreateReader(t, dds::ReliableReaderQos());
    return true;
  } catch (const vpr::Error& e) {
    EXPECT_TRUE(vpr::testing::Contains(e.what(), "permissions.p7s")) << e.what();
    return false;
  }
}

struct RoleGrants {
  const char* participant;  // in the "main" deployment
  std::vector<Topic> writes, reads;
};

// wire-v2.md, "Topics": who writes and who reads each topic.
const RoleGrants kRoles[] = {
    {"m1", {kAnswers, kMatcherStatus}, {kEnrolments, kQueries, kCommands}},             // matcher
    {"robot1", {kEnrolments, kQueries, kExtractorStatus}, {kAnswers, kMatcherStatus}},  // mapper
    {"loc1", {kQueries, kExtractorStatus}, {kAnswers, kMatcherStatus}},                 // localiser
    {"adm1", {kCommands}, {kAnswers, kMatcherStatus, kExtractorStatus}},                // admin
    {"obs1", {}, {kMatcherStatus, kExtractorStatus}},                                   // observer
    {"ops", {kCommands, kEnrolments, kQueries, kExtractorStatus},                       // admin+mapper
     {kAnswers, kMatcherStatus, kExtractorStatus}},
};

class Grants : public ::testing::TestWithParam<RoleGrants> {};

TEST_P(Grants, EveryTopicOfTheWireIsWritableAndReadableExactlyAsTheRoleTableSays) {
  VPR_REQUIRE_OPENSSL();
  const Deployments& d = Deployments::Get();
  ASSERT_TRUE(d.ok());
  const RoleGrants& role = GetParam();
  dds::Participant p(Secured(vpr::testing::ClaimTestDomain(), d.Participant("main", role.participant)),
                     std::string("security-test-") + role.participant);
  ASSERT_TRUE(p.secured());
  for (int t = 0; t < kTopicCount; ++t) {
    const Topic topic = static_cast<Topic>(t);
    const std::string name = std::string("rt/vpr/") + kTopicNames[t];
    const bool may_write = std::find(role.writes.begin(), role.writes.end(), topic) != role.writes.end();
    const bool may_read = std::find(role.reads.begin(), role.reads.end(), topic) != role.reads.end();
    EXPECT_EQ(CanCreate(p, name, TypeOf(topic), true), may_write) << role.participant << " writing " << name;
    EXPECT_EQ(CanCreate(p, name, TypeOf(topic), false), may_read) << role.participant << " reading " << name;
  }
  // Today's single request topic is granted to nobody.
  EXPECT_FALSE(CanCreate(p, "rt/vpr/descriptors", TypeOf(kEnrolments), true));
}

INSTANTIATE_TEST_SUITE_P(Roles, Grants, ::testing::ValuesIn(kRoles),
                         [](const auto& p) { return std::string(p.param.participant); });

TEST(Grants, CameraPublishesImagesOnlyAndExtractorsReadThem) {
  VPR_REQUIRE_OPENSSL();
  const Deployments& d = Deployments::Get();
  ASSERT_TRUE(d.ok());
  const int domain = vpr::testing::ClaimTestDomain();
  dds::Participant camera(Secured(domain, d.Participant("main", "cam1")), "security-test-camera");
  dds::Participant mapper(Secured(domain, d.Participant("main", "robot1")), "security-test-mapper");
  dds::Participant matcher(Secured(domain, d.Participant("main", "m1")), "security-test-matcher");
  // Any image type stands in: the topic name is what is granted.
  for (const std::string topic : {"rt/front/image_raw", "rt/robot7/rear/image_raw/compressed"}) {
    EXPECT_TRUE(CanCreate(camera, topic, TypeOf(kAnswers), true)) << topic;
    EXPECT_FALSE(CanCreate(camera, topic, TypeOf(kAnswers), false)) << topic;
    EXPECT_TRUE(CanCreate(mapper, topic, TypeOf(kAnswers), false)) << topic;
    EXPECT_FALSE(CanCreate(mapper, topic, TypeOf(kAnswers), true)) << topic;
    EXPECT_FALSE(CanCreate(matcher, topic, TypeOf(kAnswers), false)) << topic;
  }
  EXPECT_FALSE(CanCreate(camera, "rt/vpr/enrolments", TypeOf(kEnrolments), true));
  EXPECT_FALSE(CanCreate(camera, "rt/front/image_raw_extra", TypeOf(kAnswers), true));
}

TEST(Grants, NamespacedCredentialsGrantTheTopicsUnderTheNamespaceOnly) {
  VPR_REQUIRE_OPENSSL();
  const Deployments& d = Deployments::Get();
  ASSERT_TRUE(d.ok());
  const int domain = vpr::testing::ClaimTestDomain();
  dds::Participant mapper(Secured(domain, d.Participant("fleet1", "nsmap")), "security-test-ns-mapper");
  dds::Participant matcher(Secured(domain, d.Participant("fleet1", "nsmatch")), "security-test-ns-matcher");
  EXPECT_TRUE(CanCreate(mapper, "rt/fleet1/vpr/enrolments", TypeOf(kEnrolments), true));
  EXPECT_TRUE(CanCreate(mapper, "rt/fleet1/vpr/answers", TypeOf(kAnswers), false));
  EXPECT_FALSE(CanCreate(mapper, "rt/vpr/enrolments", TypeOf(kEnrolments), true));
  EXPECT_FALSE(CanCreate(mapper, "rt/fleet2/vpr/enrolments", TypeOf(kEnrolments), true));
  EXPECT_TRUE(CanCreate(matcher, "rt/fleet1/vpr/enrolments", TypeOf(kEnrolments), false));
  EXPECT_FALSE(CanCreate(matcher, "rt/vpr/enrolments", TypeOf(kEnrolments), false));
}

// Revocation is re-issuing: the same participant name re-issued as localiser loses enrolment once it
// restarts with its new folder; the folder it had refuses to start once it has the current
// revocation list.
TEST(Grants, ReissuedPermissionsTakeEffectAfterRestart) {
  VPR_REQUIRE_OPENSSL();
  TempDir tmp;
  const std::string out = tmp / "deployment";
  MakeCredentials({out, "robot9:mapper"});
  const std::string dir = out + "/participants/robot9";
  const std::string old_copy = CopyOf(dir, tmp, "robot9.old");
  const int domain = vpr::testing::ClaimTestDomain();
  {
    dds::Participant before(Secured(domain, dir), "security-test-before");
    EXPECT_TRUE(CanCreate(before, "rt/vpr/enrolments", TypeOf(kEnrolments), true));
    EXPECT_TRUE(CanCreate(before, "rt/vpr/queries", TypeOf(kQueries), true));
  }
  MakeCredentials({out, "robot9:localiser"});
  {
    dds::Participant after(Secured(domain, dir), "security-test-after");
    EXPECT_FALSE(CanCreate(after, "rt/vpr/enrolments", TypeOf(kEnrolments), true));
    EXPECT_TRUE(CanCreate(after, "rt/vpr/queries", TypeOf(kQueries), true));
  }
  // The old folder with the fleet's current revocation list: its certificate is revoked.
  fs::copy_file(dir + "/identity_crl.pem", old_copy + "/identity_crl.pem", fs::copy_options::overwrite_existing);
  const std::string error = vpr::testing::ErrorMessage([&] { dds::Participant p(Secured(domain, old_copy), "old"); });
  EXPECT_TRUE(vpr::testing::Contains(error, old_copy + "/cert.pem")) << error;
  EXPECT_TRUE(vpr::testing::Contains(error, "revoked")) << error;
}

TEST(Grants, RevokedParticipantRefusesToStartNamingItsCertificate) {
  VPR_REQUIRE_OPENSSL();
  const Deployments& d = Deployments::Get();
  ASSERT_TRUE(d.ok());
  const std::string dir = d.Participant("main", "gone");
  const std::string error = vpr::testing::ErrorMessage(
      [&] { dds::Participant p(Secured(vpr::testing::ClaimTestDomain(), dir), "security-test-gone"); });
  EXPECT_TRUE(vpr::testing::Contains(error, dir + "/cert.pem")) << error;
  EXPECT_TRUE(vpr::testing::Contains(error, "is revoked by '" + dir + "/identity_crl.pem'")) << error;
}

}  // namespace
}  // namespace vpr::security_testing
