// Topic names under an optional ROS 2 namespace.
#include "dds/topics.h"

#include <gtest/gtest.h>

#include "testing/test_support.h"

namespace vpr::dds {
namespace {

TEST(Topics, TheSixTopicsOfTheWire) {
  const TopicNames t = Topics();
  EXPECT_EQ(t.enrolments, "rt/vpr/enrolments");
  EXPECT_EQ(t.queries, "rt/vpr/queries");
  EXPECT_EQ(t.commands, "rt/vpr/commands");
  EXPECT_EQ(t.answers, "rt/vpr/answers");
  EXPECT_EQ(t.matcher_status, "rt/vpr/matcher_status");
  EXPECT_EQ(t.extractor_status, "rt/vpr/extractor_status");
}

TEST(Topics, ANamespaceGoesBeforeVprWithItsSlashesHandled) {
  EXPECT_EQ(Topics("robot1").queries, "rt/robot1/vpr/queries");
  EXPECT_EQ(Topics("/robot1").queries, "rt/robot1/vpr/queries");
  EXPECT_EQ(Topics("/fleet/robot_1/").answers, "rt/fleet/robot_1/vpr/answers");
  EXPECT_EQ(Topics("/").enrolments, "rt/vpr/enrolments") << "the root namespace is no namespace";
}

TEST(Topics, RefusesNamesRos2Refuses) {
  EXPECT_VPR_ERROR(Topics("fleet//robot"), "namespace 'fleet//robot'", "empty name token");
  EXPECT_VPR_ERROR(Topics("//"), "empty name token");
  EXPECT_VPR_ERROR(Topics("robot-1"), "namespace 'robot-1' has the character '-'");
  EXPECT_VPR_ERROR(Topics("fleet/2nd"), "must not start with a digit", "position 6");
  EXPECT_VPR_ERROR(Topics("a b"), "the character ' '");
  EXPECT_VPR_ERROR(Topics(std::string(201, 'n')), "201 bytes long (at most 200)");
  EXPECT_NO_THROW(Topics(std::string(200, 'n')));
}

}  // namespace
}  // namespace vpr::dds
