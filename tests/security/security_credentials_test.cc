// A secured vpr::dds::Participant refuses to start, naming the file, when its credentials are missing
// or invalid; it checks them itself because Fast DDS refuses bad access-control files without saying
// why. Each case breaks one file of a good folder (a per-test copy), by hand or with openssl.
#include <gtest/gtest.h>
#include <stdlib.h>

#include "dds/credential_check.h"
#include "dds/security_documents.h"
#include "dds/participant.h"
#include "dds/security_properties.h"
#include "security_testing.h"
#include "testing/dds_domain.h"
#include "testing/test_support.h"

namespace vpr::security_testing {
namespace {

using vpr::testing::Contains;
using vpr::testing::ErrorMessage;
constexpr std::time_t kDay = 24 * 3600;

dds::DdsOptions Secured(int domain, const std::string& dir) {
  dds::DdsOptions o;
  o.domain = domain;
  o.security_dir = dir;
  return o;
}

// The error a participant of folder `dir` gives at start (on a domain of this test's own).
std::string StartError(const std::string& dir, int domain = -1) {
  if (domain < 0) domain = vpr::testing::ClaimTestDomain();
  return ErrorMessage([&] { dds::Participant p(Secured(domain, dir), "security-test-refused"); });
}

// Signs `xml` with the permissions CA of deployment `root` into `out` (openssl smime, as the script).
void SignWithPermissionsCa(const std::string& xml, const std::string& root, const std::string& out) {
  const std::string in = out + ".xml";
  WriteText(in, xml);
  vpr::testing::ChildProcess openssl("/usr/bin/env", {"openssl", "smime", "-sign", "-text", "-in", in, "-out", out,
                                                           "-signer", root + "/ca/permissions_ca.pem", "-inkey",
                                                           root + "/ca/permissions_ca.key"});
  ASSERT_EQ(openssl.WaitExit(Millis(30000)), 0) << openssl.Output();
  fs::remove(in);
}

// A per-test copy of main/robot1 (a mapper), the folder each case breaks one file of.
class Credentials : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!HaveOpenssl()) GTEST_SKIP() << "openssl not found (Debian: openssl)";
    ASSERT_TRUE(Deployments::Get().ok());
    dir_ = CopyOf(Deployments::Get().Participant("main", "robot1"), tmp_);
  }
  std::string File(const std::string& name) const { return dir_ + "/" + name; }
  void Replace(const std::string& name, const std::string& from_folder) {
    fs::copy_file(from_folder + "/" + name, File(name), fs::copy_options::overwrite_existing);
  }
  const Deployments& d() const { return Deployments::Get(); }

  TempDir tmp_;
  std::string dir_;
};

TEST_F(Credentials, TheGoodFolderStartsWithItsFilesAsFastDdsProperties) {
  dds::Participant p(Secured(vpr::testing::ClaimTestDomain(), dir_), "security-test-good");
  ASSERT_TRUE(p.secured());
  ASSERT_TRUE(p.UsesProfileTransportsOnly());
  std::map<std::string, std::string> properties;
  for (const auto& property : p.get()->get_qos().properties().properties())
    properties[property.name()] = property.value();
  EXPECT_EQ(properties["dds.sec.auth.plugin"], "builtin.PKI-DH");
  EXPECT_EQ(properties["dds.sec.access.plugin"], "builtin.Access-Permissions");
  EXPECT_EQ(properties["dds.sec.crypto.plugin"], "builtin.AES-GCM-GMAC");
  EXPECT_EQ(properties["dds.sec.auth.builtin.PKI-DH.identity_ca"], "file://" + File("identity_ca.pem"));
  EXPECT_EQ(properties["dds.sec.auth.builtin.PKI-DH.identity_certificate"], "file://" + File("cert.pem"));
  EXPECT_EQ(properties["dds.sec.auth.builtin.PKI-DH.private_key"], "file://" + File("key.pem"));
  EXPECT_EQ(properties["dds.sec.auth.builtin.PKI-DH.identity_crl"], "file://" + File("identity_crl.pem"));
  EXPECT_EQ(properties["dds.sec.access.builtin.Access-Permissions.permissions_ca"],
            "file://" + File("permissions_ca.pem"));
  EXPECT_EQ(properties["dds.sec.access.builtin.Access-Permissions.governance"], "file://" + File("governance.p7s"));
  EXPECT_EQ(properties["dds.sec.access.builtin.Access-Permissions.permissions"], "file://" + File("permissions.p7s"));

  const dds::CheckedCredentials c = dds::CheckCredentials(dds::SecurityFilesIn(dir_), 0);
  EXPECT_EQ(c.subject, "CN=robot1,O=vpr");
  EXPECT_EQ(c.grant, "robot1_mapper");
}

class MissingFile : public Credentials, public ::testing::WithParamInterface<const char*> {};

TEST_P(MissingFile, IsNamedInTheError) {
  fs::remove(File(GetParam()));
  const std::string error = StartError(dir_);
  EXPECT_TRUE(Contains(error, "'" + File(GetParam()) + "' is missing")) << error;
}

INSTANTIATE_TEST_SUITE_P(EveryRequiredFile, MissingFile,
                         ::testing::Values("identity_ca.pem", "permissions_ca.pem", "governance.p7s",
                                           "permissions.p7s", "cert.pem", "key.pem"),
                         [](const auto& p) { return std::string(fs::path(p.param).stem()); });

struct Garbled {
  const char* file;
  const char* complaint;
};
class GarbledFile : public Credentials, public ::testing::WithParamInterface<Garbled> {};

TEST_P(GarbledFile, IsNamedWithWhatItIsNot) {
  WriteText(File(GetParam().file), "-----BEGIN NONSENSE-----\nbm90IGEgY3JlZGVudGlhbA==\n-----END NONSENSE-----\n");
  const std::string error = StartError(dir_);
  EXPECT_TRUE(Contains(error, "'" + File(GetParam().file) + "' " + GetParam().complaint)) << error;
}

INSTANTIATE_TEST_SUITE_P(EveryFile, GarbledFile,
                         ::testing::Values(Garbled{"identity_ca.pem", "is not a PEM certificate"},
                                           Garbled{"permissions_ca.pem", "is not a PEM certificate"},
                                           Garbled{"cert.pem", "is not a PEM certificate"},
                                           Garbled{"key.pem", "is not an unencrypted PEM private key"},
                                           Garbled{"identity_crl.pem", "is not a PEM certificate revocation list"},
                                           Garbled{"governance.p7s", "is not an S/MIME signed document"},
                                           Garbled{"permissions.p7s", "is not an S/MIME signed document"}),
                         [](const auto& p) { return std::string(fs::path(p.param.file).stem()); });

TEST_F(Credentials, CertificateOfAnotherCaIsRefusedNamingIt) {
  Replace("cert.pem", d().Participant("rogue", "robot1"));
  Replace("key.pem", d().Participant("rogue", "robot1"));
  const std::string error = StartError(dir_);
  EXPECT_TRUE(Contains(error, "'" + File("cert.pem") + "' (CN=robot1,O=vpr) is not issued by the identity CA '" +
                                  File("identity_ca.pem") + "'"))
      << error;
}

TEST_F(Credentials, KeyOfAnotherParticipantIsRefusedNamingIt) {
  Replace("key.pem", d().Participant("main", "loc1"));
  const std::string error = StartError(dir_);
  EXPECT_TRUE(Contains(error, "'" + File("key.pem") + "' is not the key of the participant certificate '" +
                                  File("cert.pem") + "'"))
      << error;
}

TEST_F(Credentials, KeyReadableByEveryUserIsRefused) {
  fs::permissions(File("key.pem"), fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read |
                                       fs::perms::others_read);
  const std::string error = StartError(dir_);
  EXPECT_TRUE(Contains(error, "'" + File("key.pem") + "' is readable or writable by every user (mode 644)")) << error;
}

TEST_F(Credentials, RevocationListOfAnotherCaIsRefused) {
  Replace("identity_crl.pem", d().Participant("rogue", "robot1"));
  const std::string error = StartError(dir_);
  EXPECT_TRUE(Contains(error, "'" + File("identity_crl.pem") + "' is not signed by the identity CA")) << error;
}

TEST_F(Credentials, GovernanceSignedByAnotherPermissionsCaIsRefused) {
  Replace("governance.p7s", d().Participant("rogue", "robot1"));
  const std::string error = StartError(dir_);
  EXPECT_TRUE(Contains(error, "'" + File("governance.p7s") + "' is not signed by the permissions CA '" +
                                  File("permissions_ca.pem") + "'"))
      << error;
}

TEST_F(Credentials, TamperedPermissionsAreRefused) {
  std::string text = ReadText(File("permissions.p7s"));
  const size_t at = text.find("<topic>rt/vpr/answers</topic>");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 29, "<topic>rt/vpr/command</topic>");  // a mapper granting itself the commands
  WriteText(File("permissions.p7s"), text);
  const std::string error = StartError(dir_);
  EXPECT_TRUE(Contains(error, "'" + File("permissions.p7s") + "' is not signed by the permissions CA")) << error;
}

TEST_F(Credentials, PermissionsOfAnotherParticipantAreRefusedNamingBothSubjects) {
  Replace("permissions.p7s", d().Participant("main", "loc1"));
  const std::string error = StartError(dir_);
  EXPECT_TRUE(Contains(error, "'" + File("permissions.p7s") + "' has no grant for the subject 'CN=robot1,O=vpr'"))
      << error;
  EXPECT_TRUE(Contains(error, "its grants name 'CN=loc1,O=vpr'")) << error;
}

TEST_F(Credentials, DomainOutsideTheGovernanceIsRefusedNamingIt) {
  dir_ = CopyOf(d().Participant("domain5", "d5"), tmp_, "d5");
  const std::string error = StartError(dir_, 6);
  EXPECT_TRUE(Contains(error, "'" + File("governance.p7s") + "' governs domains 5, not domain 6")) << error;
  dds::CheckCredentials(dds::SecurityFilesIn(dir_), 5);  // its own domain is fine
}

TEST_F(Credentials, DomainOutsideThePermissionsIsRefusedNamingThem) {
  dir_ = CopyOf(d().Participant("domain5", "d5"), tmp_, "d5");
  // The deployment's governance re-signed by its permissions CA for every domain.
  std::string governance = ReadText(d().Root("domain5") + "/governance.xml");
  const std::string five = "<domains><id>5</id></domains>";
  ASSERT_NE(governance.find(five), std::string::npos);
  governance.replace(governance.find(five), five.size(), "<domains><id_range><min>0</min><max>232</max></id_range></domains>");
  SignWithPermissionsCa(governance, d().Root("domain5"), File("governance.p7s"));
  const std::string error = StartError(dir_, 6);
  EXPECT_TRUE(Contains(error, "'" + File("permissions.p7s") + "' grant 'd5_mapper' allows domains 5, not domain 6"))
      << error;
}

TEST_F(Credentials, ExpiredAndNotYetValidCertificatesAreRefused) {
  const dds::SecurityFiles files = dds::SecurityFilesIn(dir_);
  const std::time_t now = std::time(nullptr);
  dds::CheckCredentials(files, 0, now + 300 * kDay);  // issued for 365 days
  std::string error = ErrorMessage([&] { dds::CheckCredentials(files, 0, now + 400 * kDay); });
  EXPECT_TRUE(Contains(error, "'" + File("cert.pem") + "' expired on ")) << error;
  // Two days ago neither the certificate nor its CA (made today) existed: the CA is checked first.
  error = ErrorMessage([&] { dds::CheckCredentials(files, 0, now - 2 * kDay); });
  EXPECT_TRUE(Contains(error, "'" + File("identity_ca.pem") + "' is not valid before ")) << error;
  EXPECT_TRUE(Contains(error, "clock")) << error;
}

TEST_F(Credentials, RevokedPermissionsAllowNothing) {
  // --revoke left "gone" a grant of nothing; without the revocation list its certificate alone passes.
  dir_ = CopyOf(d().Participant("main", "gone"), tmp_, "gone");
  fs::remove(File("identity_crl.pem"));
  const std::string error = StartError(dir_);
  EXPECT_TRUE(Contains(error, "'" + File("permissions.p7s") + "' grant 'gone_revoked' allows nothing")) << error;
}

// Permissions written by hand and signed with openssl by the deployment's permissions CA: what the
// grant's subject and validity may look like.
class HandSignedPermissions : public Credentials {
 protected:
  void Sign(const std::string& subject, const std::string& not_before, const std::string& not_after) {
    SignWithPermissionsCa("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<dds><permissions><grant name=\"by_hand\">"
                   "<subject_name>" + subject + "</subject_name><validity><not_before>" + not_before +
                   "</not_before><not_after>" + not_after + "</not_after></validity><allow_rule><domains>"
                   "<id_range><min>0</min><max>232</max></id_range></domains><publish><topics>"
                   "<topic>rt/vpr/queries</topic></topics></publish></allow_rule><default>DENY</default>"
                   "</grant></permissions></dds>\n",
                          d().Root("main"), File("permissions.p7s"));
  }
};

// Fast DDS 2.9.1 matched "CN=robot1, O=vpr " (blanks around attributes) and refused, silently,
// "O=vpr,CN=robot1" (another order) and "CN = robot1,O=vpr": vpr accepts and refuses the same.
TEST_F(HandSignedPermissions, SubjectWithBlanksAroundAttributesIsTheSameSubjectForFastDdsToo) {
  Sign(" CN=robot1,  O=vpr ", "2020-01-01T00:00:00", "2099-01-01T00:00:00");
  dds::Participant p(Secured(vpr::testing::ClaimTestDomain(), dir_), "security-test-hand-signed");
  EXPECT_TRUE(p.secured());  // and Fast DDS created it: it matched the grant as well
}

TEST_F(HandSignedPermissions, SubjectInAnotherAttributeOrderIsRefusedNamingThePermissions) {
  for (const std::string subject : {"O=vpr,CN=robot1", "CN = robot1,O=vpr"}) {
    Sign(subject, "2020-01-01T00:00:00", "2099-01-01T00:00:00");
    const std::string error = StartError(dir_);
    EXPECT_TRUE(Contains(error, "'" + File("permissions.p7s") + "' has no grant for the subject 'CN=robot1,O=vpr'"))
        << error;
  }
}

TEST_F(HandSignedPermissions, ExpiredOrFutureGrantIsRefusedNamingThePermissions) {
  Sign("CN=robot1,O=vpr", "2020-01-01T00:00:00", "2021-01-01T00:00:00");
  std::string error = StartError(dir_);
  EXPECT_TRUE(Contains(error, "'" + File("permissions.p7s") + "' grant 'by_hand' expired on 2021-01-01 00:00:00 UTC"))
      << error;
  Sign("CN=robot1,O=vpr", "2098-01-01T00:00:00", "2099-01-01T00:00:00");
  error = StartError(dir_);
  EXPECT_TRUE(Contains(error, "'" + File("permissions.p7s") + "' grant 'by_hand' is not valid before 2098-01-01 "
                                                              "00:00:00 UTC"))
      << error;
}

TEST_F(Credentials, FolderThatDoesNotExistIsNamed) {
  const std::string error = StartError(dir_ + "/nowhere");
  EXPECT_TRUE(Contains(error, "DDS-Security folder '" + dir_ + "/nowhere' (--security / $VPR_DDS_SECURITY) is not a "
                              "folder"))
      << error;
}

TEST_F(Credentials, EnvironmentNamesTheDefaultFolderAndNoneOverridesIt) {
  fs::remove(File("key.pem"));
  ASSERT_EQ(::setenv("VPR_DDS_SECURITY", dir_.c_str(), 1), 0);
  dds::DdsOptions o;
  o.domain = vpr::testing::ClaimTestDomain();
  EXPECT_EQ(dds::SecurityDir(o), dir_);
  const std::string error = ErrorMessage([&] { dds::Participant p(o, "security-test-env"); });
  EXPECT_TRUE(Contains(error, "'" + File("key.pem") + "' is missing")) << error;
  o.security_dir = "none";
  EXPECT_EQ(dds::SecurityDir(o), "");
  dds::Participant unsecured(o, "security-test-env-none");
  EXPECT_FALSE(unsecured.secured());
  ::unsetenv("VPR_DDS_SECURITY");
}

// A secure profile: the XML sets the dds.sec.* properties itself; its files are checked the same way.
class SecureProfile : public Credentials {
 protected:
  // loopback.xml as profile `name` with the DDS-Security properties of this folder, the private key's
  // URI written `key_uri_prefix` + path.
  dds::DdsOptions Profile(const std::string& name, const std::string& key_uri_prefix) {
    std::string properties = "<propertiesPolicy><properties>";
    auto add = [&](const std::string& n, const std::string& v) {
      properties += "<property><name>" + n + "</name><value>" + v + "</value></property>";
    };
    add("dds.sec.auth.plugin", "builtin.PKI-DH");
    add("dds.sec.auth.builtin.PKI-DH.identity_ca", "file://" + File("identity_ca.pem"));
    add("dds.sec.auth.builtin.PKI-DH.identity_certificate", "file://" + File("cert.pem"));
    add("dds.sec.auth.builtin.PKI-DH.private_key", key_uri_prefix + File("key.pem"));
    add("dds.sec.access.plugin", "builtin.Access-Permissions");
    add("dds.sec.access.builtin.Access-Permissions.permissions_ca", "file://" + File("permissions_ca.pem"));
    add("dds.sec.access.builtin.Access-Permissions.governance", "file://" + File("governance.p7s"));
    add("dds.sec.access.builtin.Access-Permissions.permissions", "file://" + File("permissions.p7s"));
    add("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
    properties += "</properties></propertiesPolicy>";
    std::string xml = ReadText(std::string(VPR_DEPLOY_DDS_DIR) + "/loopback.xml");
    auto replace = [&](const std::string& from, const std::string& to) {
      const size_t at = xml.find(from);
      EXPECT_NE(at, std::string::npos) << from;
      if (at != std::string::npos) xml.replace(at, from.size(), to);
    };
    replace("<participant profile_name=\"loopback\" is_default_profile=\"true\">",
            "<participant profile_name=\"" + name + "\">");
    replace("<rtps>", "<rtps>" + properties);
    // Transport ids are global to Fast DDS's profiles: this copy's must not clash with loopback.xml's.
    for (const std::string id : {"vpr_udp_loopback", "vpr_shm"})
      for (size_t at = xml.find(">" + id + "<"); at != std::string::npos; at = xml.find(">" + id + "<", at + 1))
        xml.replace(at + 1, id.size(), id + "_" + name);
    const std::string path = tmp_ / (name + ".xml");
    WriteText(path, xml);
    dds::DdsOptions o;
    o.domain = vpr::testing::ClaimTestDomain();
    o.profiles_file = path;
    o.profile = name;
    o.security_dir = "none";
    return o;
  }
};

TEST_F(SecureProfile, StartsWhenItsFilesAreGood) {
  dds::Participant p(Profile("secure_good", "file://"), "security-test-secure-profile");
  EXPECT_TRUE(p.secured());
}

TEST_F(SecureProfile, MissingFileIsNamed) {
  fs::remove(File("cert.pem"));
  const std::string error = ErrorMessage([&] { dds::Participant p(Profile("secure_missing", "file://"), "x"); });
  EXPECT_TRUE(Contains(error, "'" + File("cert.pem") + "' is missing")) << error;
}

TEST_F(SecureProfile, UriWithoutTheTwoSlashesIsNamedWithItsProperty) {
  const std::string error = ErrorMessage([&] { dds::Participant p(Profile("secure_uri", "file:"), "x"); });
  EXPECT_TRUE(Contains(error, "property 'dds.sec.auth.builtin.PKI-DH.private_key' is 'file:" + File("key.pem") + "'"))
      << error;
}

}  // namespace
}  // namespace vpr::security_testing
