// The shared DDS flags (dds/dds_flags.h) parsed as every executable parses them: --domain defaults to
// $ROS_DOMAIN_ID (ROS 2's rule: unset or empty = 0), the flag wins over the variable, a bad value of
// either is a usage error naming its origin; --namespace lands in DdsOptions::topic_namespace and is
// checked by ROS 2's name rules while parsing.
#include "dds/dds_flags.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <optional>

#include "testing/command_line_testing.h"

namespace vpr::dds {
namespace {

class DdsFlags : public ::testing::Test {
 protected:
  void SetUp() override {
    if (const char* v = std::getenv(kDomainIdVariable)) saved_ = v;
    ::unsetenv(kDomainIdVariable);
  }
  void TearDown() override {
    if (saved_) {
      ::setenv(kDomainIdVariable, saved_->c_str(), 1);
    } else {
      ::unsetenv(kDomainIdVariable);
    }
  }
  static DdsOptions Parse(std::vector<std::string> args) {
    return vpr::testing::ParseFlags("vpr-test", &AddDdsFlags, std::move(args));
  }
  static std::string Error(std::vector<std::string> args) {
    return vpr::testing::UsageErrorOf([&] { Parse(std::move(args)); });
  }
  std::optional<std::string> saved_;
};

TEST_F(DdsFlags, WithoutFlagOrVariableTheDomainIsZeroAndThereIsNoNamespace) {
  const DdsOptions o = Parse({});
  EXPECT_EQ(o.domain, 0);
  EXPECT_EQ(o.topic_namespace, "");
}

TEST_F(DdsFlags, RosDomainIdIsTheDefaultDomainAndTheFlagWins) {
  ::setenv(kDomainIdVariable, "17", 1);
  EXPECT_EQ(Parse({}).domain, 17);
  EXPECT_EQ(Parse({"--domain", "3"}).domain, 3);
  EXPECT_EQ(Parse({"--domain", "0"}).domain, 0) << "an explicit 0 is not 'unset'";
  ::setenv(kDomainIdVariable, "232", 1);
  EXPECT_EQ(Parse({}).domain, 232);
  ::setenv(kDomainIdVariable, "", 1);
  EXPECT_EQ(Parse({}).domain, 0) << "ROS 2 reads an empty ROS_DOMAIN_ID as unset";
}

TEST_F(DdsFlags, ABadRosDomainIdIsAUsageErrorNamingTheVariableUnlessTheFlagIsGiven) {
  ::setenv(kDomainIdVariable, "300", 1);
  EXPECT_EQ(Error({}), "--domain: 300 is outside 0..232 (from $ROS_DOMAIN_ID; --domain N overrides it)");
  EXPECT_EQ(Parse({"--domain", "5"}).domain, 5) << "the variable is not read when the flag is given";
  ::setenv(kDomainIdVariable, "front", 1);
  EXPECT_EQ(Error({}), "--domain: 'front' is not an integer (0..232) (from $ROS_DOMAIN_ID; --domain N overrides it)");
  ::unsetenv(kDomainIdVariable);
  EXPECT_EQ(Error({"--domain", "233"}), "--domain: 233 is outside 0..232");
}

TEST_F(DdsFlags, NamespaceLandsInItsFieldAndFollowsRosNameRules) {
  EXPECT_EQ(Parse({"--namespace", "fleet/robot_1"}).topic_namespace, "fleet/robot_1");
  EXPECT_EQ(Parse({"--namespace", "/robot1/"}).topic_namespace, "/robot1/") << "kept as given; Topics() strips";
  EXPECT_EQ(Error({"--namespace", "robot-1"}),
            "--namespace: namespace 'robot-1' has the character '-' (ROS 2 names are letters, digits and '_' "
            "separated by '/')");
  EXPECT_EQ(Error({"--namespace", "fleet//a"}), "--namespace: namespace 'fleet//a' has an empty name token ('//')");
  EXPECT_EQ(
      Error({"--namespace", "2nd"}).rfind("--namespace: namespace '2nd': a name token must not start with a digit", 0),
      0u);
}

}  // namespace
}  // namespace vpr::dds
