// What vpr reads of governance and permissions XML (idl/dds/security_documents.h), on documents written
// here by hand: domains, grants, validity, subject comparison, and errors naming the document.
#include <gtest/gtest.h>

#include "dds/security_documents.h"
#include "testing/test_support.h"

namespace vpr::dds {
namespace {

using vpr::testing::Contains;
using vpr::testing::ErrorMessage;

const char* kGovernance = R"(<?xml version="1.0" encoding="UTF-8"?>
<dds>
  <domain_access_rules>
    <domain_rule>
      <domains><id>3</id><id_range><min>10</min><max>20</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
    </domain_rule>
    <domain_rule>
      <domains><id_range><min>200</min></id_range></domains>
    </domain_rule>
  </domain_access_rules>
</dds>)";

TEST(SecurityDocuments, GovernanceDomainsOfEveryRuleWithOpenRanges) {
  const std::vector<DomainSet> rules = GovernedDomains(kGovernance, "gov.p7s");
  ASSERT_EQ(rules.size(), 2u);
  for (long d : {3L, 10L, 15L, 20L}) EXPECT_TRUE(rules[0].Contains(d)) << d;
  for (long d : {0L, 4L, 9L, 21L, 200L}) EXPECT_FALSE(rules[0].Contains(d)) << d;
  EXPECT_TRUE(rules[1].Contains(200));
  EXPECT_TRUE(rules[1].Contains(232));
  EXPECT_FALSE(rules[1].Contains(199));
  EXPECT_EQ(rules[0].ToString(), "3, 10-20");
  EXPECT_EQ(rules[1].ToString(), "200-");
  EXPECT_EQ(DomainSet{}.ToString(), "none");
}

const char* kPermissions = R"(<?xml version="1.0" encoding="UTF-8"?>
<dds>
  <permissions>
    <grant name="a">
      <subject_name> CN=a,O=vpr </subject_name>
      <validity><not_before>2026-01-02T03:04:05</not_before><not_after>2027-01-02T03:04:05Z</not_after></validity>
      <allow_rule><domains><id>7</id></domains><publish><topics><topic>x</topic></topics></publish></allow_rule>
      <allow_rule><domains><id_range><min>1</min><max>2</max></id_range></domains></allow_rule>
      <default>DENY</default>
    </grant>
    <grant name="b">
      <subject_name>CN=b,O=vpr</subject_name>
      <validity><not_before>2026-01-01T00:00:00</not_before><not_after>2026-01-01T00:00:01</not_after></validity>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>)";

TEST(SecurityDocuments, PermissionsGrantsWithSubjectValidityAndAllowedDomains) {
  const std::vector<PermissionsGrant> grants = PermissionsGrants(kPermissions, "perm.p7s");
  ASSERT_EQ(grants.size(), 2u);
  EXPECT_EQ(grants[0].name, "a");
  EXPECT_EQ(grants[0].subject_name, "CN=a,O=vpr");
  // 2026-01-01 is 56 x 365 + 14 leap days = 20454 days after 1970-01-01; then 1 day, 03:04:05.
  const std::time_t jan2 = (20454L + 1) * 86400 + 3 * 3600 + 4 * 60 + 5;
  EXPECT_EQ(grants[0].not_before, jan2);
  EXPECT_EQ(grants[0].not_after, jan2 + 365 * 86400);  // 2026 is not a leap year
  ASSERT_EQ(grants[0].allow_domains.size(), 2u);
  EXPECT_TRUE(grants[0].allow_domains[0].Contains(7));
  EXPECT_FALSE(grants[0].allow_domains[0].Contains(1));
  EXPECT_TRUE(grants[0].allow_domains[1].Contains(2));
  EXPECT_EQ(grants[0].default_action, "DENY");
  EXPECT_TRUE(grants[1].allow_domains.empty());
  EXPECT_EQ(grants[1].not_after - grants[1].not_before, 1);
}

TEST(SecurityDocuments, DatesAreUtcAndMalformedOnesAreRejected) {
  EXPECT_EQ(ParseUtcDateTime("1970-01-01T00:00:00"), 0);
  EXPECT_EQ(ParseUtcDateTime("1970-01-02T00:00:01Z"), 86401);
  EXPECT_EQ(ParseUtcDateTime("2000-03-01T00:00:00"), 951868800);  // date -u -d 2000-03-01 +%s
  EXPECT_EQ(ParseUtcDateTime("yesterday"), -1);
  EXPECT_EQ(ParseUtcDateTime("2000-03-01T00:00:00+02:00"), -1);
  EXPECT_EQ(FormatUtcDateTime(951868800), "2000-03-01 00:00:00 UTC");
}

TEST(SecurityDocuments, BrokenDocumentsAreRefusedNamingTheFile) {
  std::string e = ErrorMessage([] { GovernedDomains("<dds><domain_access_rules>", "/x/governance.p7s"); });
  EXPECT_TRUE(Contains(e, "'/x/governance.p7s' is not well-formed XML")) << e;
  e = ErrorMessage([] { GovernedDomains("<dds><permissions/></dds>", "/x/governance.p7s"); });
  EXPECT_TRUE(Contains(e, "'/x/governance.p7s' has no <domain_access_rules> element")) << e;
  e = ErrorMessage([] { PermissionsGrants("<dds><permissions></permissions></dds>", "/x/permissions.p7s"); });
  EXPECT_TRUE(Contains(e, "'/x/permissions.p7s' has no <grant>")) << e;
  e = ErrorMessage([] {
    PermissionsGrants("<dds><permissions><grant name=\"g\"><subject_name>CN=a</subject_name><validity>"
                      "<not_before>soon</not_before><not_after>2030-01-01T00:00:00</not_after></validity>"
                      "</grant></permissions></dds>",
                      "/x/permissions.p7s");
  });
  EXPECT_TRUE(Contains(e, "'/x/permissions.p7s': grant 'g' has <not_before> 'soon'")) << e;
  e = ErrorMessage([] {
    GovernedDomains("<dds><domain_access_rules><domain_rule><domains><id>-3</id></domains></domain_rule>"
                    "</domain_access_rules></dds>",
                    "/x/governance.p7s");
  });
  EXPECT_TRUE(Contains(e, "'-3' on line 1 is not a domain id")) << e;
}

TEST(SecurityDocuments, DistinguishedNamesMatchAsFastDdsMatchesThem) {
  EXPECT_TRUE(SameDistinguishedName("CN=robot1,O=vpr", "CN=robot1,O=vpr"));
  EXPECT_TRUE(SameDistinguishedName(" CN=robot1,  O=vpr ", "CN=robot1,O=vpr"));
  EXPECT_FALSE(SameDistinguishedName("O=vpr,CN=robot1", "CN=robot1,O=vpr"));
  EXPECT_FALSE(SameDistinguishedName("CN = robot1,O=vpr", "CN=robot1,O=vpr"));
  EXPECT_FALSE(SameDistinguishedName("cn=robot1,o=vpr", "CN=robot1,O=vpr"));
  EXPECT_FALSE(SameDistinguishedName("CN=robot1", "CN=robot1,O=vpr"));
  EXPECT_FALSE(SameDistinguishedName("CN=robot10,O=vpr", "CN=robot1,O=vpr"));
}

}  // namespace
}  // namespace vpr::dds
