// What an outsider on the network reads of the services' traffic under the governance that
// make_credentials.sh ships: the real vpr-matcher and a MatcherClient over UDP loopback only (every
// byte on the wire), every packet of the loopback interface captured (packet_capture.h, in a network
// namespace of the test's own: tests/security/in_network_namespace.sh). A mapper enrols a reference
// whose source and metadata (the "place") carry a random marker, then queries it and gets the place
// back in the answer. Unsecured, as a control in the same test, the capture holds the marker and the
// descriptor's values in plain text; secured, neither (and the kernel dropped no packet of it, so
// "not found" means not sent). What stays readable by the DDS-Security specification (docs/security.md,
// "What stays visible"): the participant announcements and the authentication handshake, which carries
// each participant's certificate and permissions document, topic names included.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "io/vocabulary_file.h"
#include "matcher_client.h"
#include "packet_capture.h"
#include "security_testing.h"
#include "testing/dds_domain.h"

namespace vpr::security_testing {
namespace {

constexpr int kV = 32, kK = 64;
constexpr Millis kRequestTimeout{20000};
const std::string kProfiles = std::string(VPR_DEPLOY_DDS_DIR) + "/loopback_single_transport.xml";

VladDescriptor Descriptor(uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> normal;
  VladDescriptor d;
  d.V = kV;
  d.K = kK;
  d.words = {2, 7, 11, 19};
  d.values.resize(d.words.size() * kK);
  double sq = 0;
  for (float& v : d.values) {
    v = normal(rng);
    sq += double{v} * v;
  }
  for (float& v : d.values) v = static_cast<float>(v / std::sqrt(sq));
  return d;
}

std::string RandomMarker() {
  std::random_device device;
  std::mt19937_64 rng(device());
  return "place-marker-" + std::to_string(rng());
}

// The bytes of 16 of the descriptor's values as they are serialised (CDR, little-endian floats on x86).
std::string ValueBytes(const VladDescriptor& d) {
  return std::string(reinterpret_cast<const char*>(d.values.data() + 8), 16 * sizeof(float));
}

class WireCapture : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!HaveOpenssl()) GTEST_SKIP() << "openssl not found (Debian: openssl)";
    if (!capture_.ok())
      GTEST_SKIP() << "cannot capture packets (" << capture_.error()
                   << "): run under tests/security/in_network_namespace.sh";
    ASSERT_TRUE(Deployments::Get().ok());
    std::mt19937 rng(3);
    std::normal_distribution<float> normal;
    std::vector<float> centroids(kV * kK);
    for (float& c : centroids) c = normal(rng);
    Vocabulary v(VocabularyInfo{"synthetic", "none", 4, 1.f}, kV, kK, std::move(centroids));
    vocab_ = tmp_ / "test.vocab";
    WriteVocabulary(vocab_, v);
    vocabulary_id_ = v.id();
  }

  // A matcher and a mapper's client on a domain of their own, UDP loopback only: one enrolment whose
  // source and metadata hold `marker`, one query answered with it.
  void Exchange(bool secured, const std::string& marker, const VladDescriptor& d) {
    const int domain = vpr::testing::ClaimTestDomain();
    const Deployments& deployments = Deployments::Get();
    vpr::testing::ChildProcess matcher(
        VPR_MATCHER_EXE, {"--vocab", vocab_, "--domain", std::to_string(domain), "--id", "wire-matcher",
                          "--dds-profiles", kProfiles, "--dds-profile", "loopback_udp", "--security",
                          secured ? deployments.Participant("main", "m1") : "none"});
    client::ClientOptions o;
    o.dds.domain = domain;
    o.dds.profiles_file = kProfiles;
    o.dds.profile = "loopback_udp";
    o.dds.security_dir = secured ? deployments.Participant("main", "robot1") : "none";
    o.vocabulary_id = vocabulary_id_;
    o.name = "security-wire-test";
    o.topics = {client::RequestTopic::kEnrolments, client::RequestTopic::kQueries};
    client::MatcherClient mapper(o);
    ASSERT_TRUE(mapper.WaitForMatcher(kRequestTimeout)) << matcher.Output();
    const std::string metadata = "{\"place\":\"" + marker + "\"}";
    const ReferenceId id = mapper.Enrol(d, "robot-" + marker, 1, 1000, metadata, kRequestTimeout);
    const client::QueryAnswer answer = mapper.Query(d, {}, kRequestTimeout);
    ASSERT_FALSE(answer.matches.empty());
    EXPECT_EQ(answer.matches[0].reference_id, id);
    EXPECT_EQ(answer.matches[0].metadata, metadata);  // the place went out and came back
    EXPECT_EQ(answer.matches[0].source, "robot-" + marker);
    EXPECT_EQ(matcher.Interrupt(), 0) << matcher.Output();
  }

  PacketCapture capture_;
  TempDir tmp_;
  std::string vocab_, vocabulary_id_;
};

TEST_F(WireCapture, AnOutsiderOnTheWireReadsNoPlaceAndNoDescriptorOfTheSecuredServices) {
  // Control: unsecured, the same exchange is readable on the wire (so the capture sees the traffic).
  const VladDescriptor plain = Descriptor(1), secret = Descriptor(2);
  const std::string plain_marker = RandomMarker(), secret_marker = RandomMarker();
  capture_.Clear();
  Exchange(false, plain_marker, plain);
  EXPECT_TRUE(capture_.Contains(plain_marker)) << capture_.packets() << " packets captured";
  EXPECT_TRUE(capture_.Contains(ValueBytes(plain)));

  capture_.Clear();
  Exchange(true, secret_marker, secret);
  const size_t descriptor_bytes = secret.values.size() * sizeof(float);
  EXPECT_GT(capture_.bytes(), 2 * descriptor_bytes) << "the secured exchange did not go over the wire";
  EXPECT_FALSE(capture_.Contains(secret_marker)) << "the place (source, metadata) is readable on the wire";
  EXPECT_FALSE(capture_.Contains(ValueBytes(secret))) << "the descriptor's values are readable on the wire";
  EXPECT_EQ(capture_.drops(), 0u) << "the capture lost packets: a negative result above means nothing";
}

}  // namespace
}  // namespace vpr::security_testing
