// Secured participants over loopback DDS with credentials from deploy/security/make_credentials.sh:
// a mapper's enrolment reaches a matcher over UDP and over shared memory; participants without
// credentials, with another CA's, or with a revoked certificate get nothing through, and the secured
// peer counts and reports them. Every negative result is read after a positive control that ran in
// the same window (a pair that did exchange), so "nothing arrived" is not "too early to tell".
#include <gtest/gtest.h>

#include <map>
#include <set>

#include "dds/decode_guard.h"
#include "dds/participant.h"
#include "dds/qos.h"
#include "dds/topics.h"
#include "dds/wire_version.h"
#include "security_testing.h"
#include "testing/dds_domain.h"

namespace vpr::security_testing {
namespace {

namespace fdds = eprosima::fastdds::dds;
const std::string kEnrolments = dds::Topics().enrolments;  // granted to mapper and matcher (docs/security.md)
const std::string kSingleTransports = std::string(VPR_DEPLOY_DDS_DIR) + "/loopback_single_transport.xml";

dds::DdsOptions Options(int domain, const std::string& security_dir, const std::string& profile = "loopback",
                        const std::string& file = "") {
  dds::DdsOptions o;
  o.domain = domain;
  o.profiles_file = file;
  o.profile = profile;
  o.security_dir = security_dir.empty() ? "none" : security_dir;
  return o;
}

vpr_msgs::msg::Descriptor Enrolment(const std::string& client, uint64_t sequence) {
  vpr_msgs::msg::Descriptor d;
  d.wire_version(dds::kWireVersion);
  d.client_id(client);
  d.sequence_number(sequence);
  d.source("cam0");
  d.frame(static_cast<int64_t>(100 + sequence));
  d.vocabulary_id("0badc0de");
  d.num_words(4);
  d.dim(2);
  d.kind(vpr_msgs::msg::KIND_ENROL);
  d.words({1, 3});
  d.values({0.5f, -0.5f, 0.25f, 0.75f});
  return d;
}

// One participant with a writer and a reader of Descriptor on `topic` (either may be skipped).
struct Peer {
  Peer(const dds::DdsOptions& options, const std::string& name, const std::string& topic, bool write, bool read)
      : participant(options, name) {
    // A participant that reads registers the reader's type support (dds/decode_guard.h).
    fdds::Topic* t = participant.GetTopic(topic, read ? dds::ReaderType<vpr_msgs::msg::Descriptor>()
                                                      : dds::WriterType<vpr_msgs::msg::Descriptor>());
    if (write) writer = participant.CreateWriter(t, dds::ReliableWriterQos(), &writer_end);
    if (read) reader = participant.CreateReader(t, dds::ReliableReaderQos(dds::kEnrolmentReaderSamples), &reader_end);
  }
  ~Peer() {
    if (writer) writer->set_listener(nullptr);
    if (reader) reader->set_listener(nullptr);
  }
  std::set<std::string> ClientsRead() {
    std::set<std::string> out;
    for (const auto& d : reader_end.Received()) out.insert(d.client_id());
    return out;
  }
  dds::Participant participant;
  Endpoint<vpr_msgs::msg::Descriptor> writer_end, reader_end;
  fdds::DataWriter* writer = nullptr;
  fdds::DataReader* reader = nullptr;
};

void ExpectSecurePairExchanges(const std::string& profile, const std::string& file) {
  const Deployments& d = Deployments::Get();
  ASSERT_TRUE(d.ok());
  const int domain = vpr::testing::ClaimTestDomain();
  Peer matcher(Options(domain, d.Participant("main", "m1"), profile, file), "security-test-matcher", kEnrolments,
               false, true);
  Peer mapper(Options(domain, d.Participant("main", "robot1"), profile, file), "security-test-mapper", kEnrolments,
              true, false);
  ASSERT_TRUE(matcher.participant.secured());
  ASSERT_TRUE(matcher.participant.UsesProfileTransportsOnly());
  ASSERT_TRUE(mapper.writer_end.WaitMatched(1));
  ASSERT_TRUE(matcher.reader_end.WaitMatched(1));
  for (uint64_t seq = 1; seq <= 3; ++seq) {
    vpr_msgs::msg::Descriptor e = Enrolment("robot1-client", seq);
    ASSERT_TRUE(mapper.writer->write(&e));
  }
  ASSERT_TRUE(matcher.reader_end.WaitSamples(3));
  const std::vector<vpr_msgs::msg::Descriptor> got = matcher.reader_end.Received();
  ASSERT_EQ(got.size(), 3u);
  for (uint64_t i = 0; i < 3; ++i) {
    EXPECT_EQ(got[i].client_id(), "robot1-client");
    EXPECT_EQ(got[i].sequence_number(), i + 1);
    EXPECT_EQ(got[i].frame(), static_cast<int64_t>(101 + i));
    EXPECT_EQ(got[i].words(), (std::vector<int32_t>{1, 3}));
    EXPECT_EQ(got[i].values(), (std::vector<float>{0.5f, -0.5f, 0.25f, 0.75f}));
  }
  // Each authenticated the other, and refused nobody.
  EXPECT_GE(matcher.participant.authenticated_participants(), 1u);
  EXPECT_GE(mapper.participant.authenticated_participants(), 1u);
  EXPECT_EQ(matcher.participant.refused_participants(), 0u);
}

TEST(SecureExchange, MapperEnrolmentReachesMatcherOverUdpLoopback) {
  VPR_REQUIRE_OPENSSL();
  ExpectSecurePairExchanges("loopback_udp", kSingleTransports);
}

TEST(SecureExchange, MapperEnrolmentReachesMatcherOverSharedMemory) {
  VPR_REQUIRE_OPENSSL();
  ExpectSecurePairExchanges("loopback_shm", kSingleTransports);
}

TEST(SecureExchange, MapperEnrolmentReachesMatcherWithTheShippedLoopbackProfile) {
  VPR_REQUIRE_OPENSSL();
  ExpectSecurePairExchanges("loopback", "");
}

TEST(SecureExchange, UnsecuredParticipantNeitherReadsNorWritesASecuredTopic) {
  VPR_REQUIRE_OPENSSL();
  const Deployments& d = Deployments::Get();
  ASSERT_TRUE(d.ok());
  const int domain = vpr::testing::ClaimTestDomain();
  Peer matcher(Options(domain, d.Participant("main", "m1")), "security-test-matcher", kEnrolments, false, true);
  Peer mapper(Options(domain, d.Participant("main", "robot1")), "security-test-mapper", kEnrolments, true, false);
  // The intruder reads and writes the same topic; a second unsecured participant is its control.
  Peer intruder(Options(domain, ""), "security-test-intruder", kEnrolments, true, true);
  Peer control(Options(domain, ""), "security-test-control", kEnrolments, true, true);
  ASSERT_FALSE(intruder.participant.secured());

  ASSERT_TRUE(mapper.writer_end.WaitMatched(1));
  ASSERT_TRUE(matcher.reader_end.WaitMatched(1));
  // Both unsecured writers matched both unsecured readers (their own and the other's) before writing:
  // the topic is volatile, so a sample written before a reader matched never reaches it.
  ASSERT_TRUE(intruder.writer_end.WaitMatched(2));
  ASSERT_TRUE(control.writer_end.WaitMatched(2));
  vpr_msgs::msg::Descriptor from_intruder = Enrolment("intruder", 1), from_control = Enrolment("control", 1),
                       from_mapper = Enrolment("robot1", 1);
  ASSERT_TRUE(intruder.writer->write(&from_intruder));
  ASSERT_TRUE(control.writer->write(&from_control));
  ASSERT_TRUE(mapper.writer->write(&from_mapper));
  ASSERT_TRUE(control.reader_end.WaitSamples(2));   // the unsecured pair works in this window
  ASSERT_TRUE(intruder.reader_end.WaitSamples(2));
  ASSERT_TRUE(matcher.reader_end.WaitSamples(1));   // and so does the secured one
  // A second round after both pairs exchanged: still nothing crosses.
  vpr_msgs::msg::Descriptor again = Enrolment("robot1", 2);
  ASSERT_TRUE(mapper.writer->write(&again));
  ASSERT_TRUE(matcher.reader_end.WaitSamples(2));

  EXPECT_EQ(matcher.ClientsRead(), std::set<std::string>{"robot1"});
  EXPECT_EQ(intruder.ClientsRead(), (std::set<std::string>{"intruder", "control"}));
  EXPECT_EQ(matcher.reader_end.matched(), 1);  // the mapper only
  EXPECT_EQ(mapper.writer_end.matched(), 1);   // the matcher only
  EXPECT_EQ(intruder.writer_end.matched(), 2);  // its own reader and the control's
}

// The rogue has a complete folder of another CA, with the real mapper's name: it passes its own checks
// and announces itself, and each secured peer refuses it, whichever side of the handshake it is on
// (reported by Fast DDS, or after the grace period without authentication).
TEST(SecureExchange, ParticipantOfAnotherCaIsRefusedAndReportedByEveryRunningPeer) {
  VPR_REQUIRE_OPENSSL();
  const Deployments& d = Deployments::Get();
  ASSERT_TRUE(d.ok());
  const int domain = vpr::testing::ClaimTestDomain();
  std::mutex mutex;  // before the peers: their callbacks use it until they are gone
  std::map<std::string, std::set<std::string>> reported;  // by whom -> GUID prefixes
  Peer matcher(Options(domain, d.Participant("main", "m1")), "security-test-matcher", kEnrolments, false, true);
  Peer mapper(Options(domain, d.Participant("main", "robot1")), "security-test-mapper", kEnrolments, true, false);
  for (auto [peer, who] : {std::pair{&matcher, "matcher"}, std::pair{&mapper, "mapper"}}) {
    peer->participant.SetAuthenticationGrace(Millis(5000));
    peer->participant.OnRefusedParticipant([&, who = std::string(who)](const dds::RefusedParticipant& r) {
      std::lock_guard<std::mutex> lock(mutex);
      reported[who].insert(r.guid_prefix);
    });
  }
  Peer rogue(Options(domain, d.Participant("rogue", "robot1")), "security-test-rogue", kEnrolments, true, false);
  ASSERT_TRUE(rogue.participant.secured());

  ASSERT_TRUE(mapper.writer_end.WaitMatched(1));
  ASSERT_TRUE(WaitUntil([&] {
    return matcher.participant.refused_participants() >= 1 && mapper.participant.refused_participants() >= 1;
  })) << "refused: matcher " << matcher.participant.refused_participants() << ", mapper "
      << mapper.participant.refused_participants();
  vpr_msgs::msg::Descriptor from_rogue = Enrolment("rogue", 1), from_mapper = Enrolment("robot1", 1);
  ASSERT_TRUE(rogue.writer->write(&from_rogue));
  ASSERT_TRUE(mapper.writer->write(&from_mapper));
  ASSERT_TRUE(matcher.reader_end.WaitSamples(1));

  EXPECT_EQ(matcher.ClientsRead(), std::set<std::string>{"robot1"});
  EXPECT_EQ(matcher.reader_end.matched(), 1);
  EXPECT_EQ(rogue.writer_end.matched(), 0);
  std::ostringstream rogue_prefix;
  rogue_prefix << rogue.participant.get()->guid().guidPrefix;
  std::lock_guard<std::mutex> lock(mutex);
  EXPECT_EQ(reported["matcher"], std::set<std::string>{rogue_prefix.str()});
  EXPECT_EQ(reported["mapper"], std::set<std::string>{rogue_prefix.str()});
  EXPECT_EQ(matcher.participant.refused_participants(), 1u);
  EXPECT_EQ(matcher.participant.authenticated_participants(), 1u);  // the mapper
}

TEST(SecureExchange, SupersededCertificateIsRefusedByAPeerWithTheCurrentRevocationList) {
  VPR_REQUIRE_OPENSSL();
  const Deployments& d = Deployments::Get();
  ASSERT_TRUE(d.ok());
  const int domain = vpr::testing::ClaimTestDomain();
  Peer matcher(Options(domain, d.Participant("main", "m1")), "security-test-matcher", kEnrolments, false, true);
  matcher.participant.SetAuthenticationGrace(Millis(5000));
  matcher.participant.OnRefusedParticipant([](const dds::RefusedParticipant&) {});
  Peer mapper(Options(domain, d.Participant("main", "robot1")), "security-test-mapper", kEnrolments, true, false);
  // "moved" was a mapper and is now a localiser; its old host still has the mapper folder (and the
  // revocation list of then, so its own checks pass).
  Peer old(Options(domain, d.Kept("moved")), "security-test-old-mapper", kEnrolments, true, false);

  ASSERT_TRUE(mapper.writer_end.WaitMatched(1));
  ASSERT_TRUE(WaitUntil([&] { return matcher.participant.refused_participants() >= 1; }))
      << "the matcher never reported refusing the superseded certificate";
  vpr_msgs::msg::Descriptor from_old = Enrolment("old", 1), from_mapper = Enrolment("robot1", 1);
  ASSERT_TRUE(old.writer->write(&from_old));
  ASSERT_TRUE(mapper.writer->write(&from_mapper));
  ASSERT_TRUE(matcher.reader_end.WaitSamples(1));
  EXPECT_EQ(matcher.ClientsRead(), std::set<std::string>{"robot1"});
  EXPECT_EQ(old.writer_end.matched(), 0);
}

}  // namespace
}  // namespace vpr::security_testing
