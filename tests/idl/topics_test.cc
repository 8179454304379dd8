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

// ROS topic /X is DDS topic rt/X; a camera's topics are image_transport's.
TEST(Topics, RosTopicsAndCameraTopicsWithOrWithoutTheLeadingSlash) {
  EXPECT_EQ(RosTopic("/zed/left/image_rect_color"), "rt/zed/left/image_rect_color");
  EXPECT_EQ(RosTopic("zed/left/image_rect_color"), "rt/zed/left/image_rect_color");
  EXPECT_EQ(RosName("/zed/left/image_rect_color"), "zed/left/image_rect_color");
  EXPECT_EQ(ImageTopic("front"), "rt/front/image_raw");
  EXPECT_EQ(ImageTopic("/front"), "rt/front/image_raw") << "not rt//front/image_raw, which no ROS 2 camera uses";
  EXPECT_EQ(CompressedImageTopic("/robot1/front"), "rt/robot1/front/image_raw/compressed");
}

TEST(Topics, RefusesTopicAndCameraNamesRos2Refuses) {
  EXPECT_VPR_ERROR(RosTopic(""), "topic '' is empty");
  EXPECT_VPR_ERROR(RosTopic("/"), "topic '/' ends with '/'");
  EXPECT_VPR_ERROR(RosTopic("/zed/left/"), "topic '/zed/left/' ends with '/'");
  EXPECT_VPR_ERROR(RosTopic("//zed"), "topic '//zed' has an empty name token");
  EXPECT_VPR_ERROR(RosTopic("~/image"), "topic '~/image' has the character '~'");
  EXPECT_VPR_ERROR(RosTopic("/cam/{node}"), "the character '{'");
  EXPECT_VPR_ERROR(RosTopic("/3d/points"), "must not start with a digit", "position 0");
  EXPECT_VPR_ERROR(RosTopic(std::string(231, 't')), "231 bytes long (at most 230)");
  EXPECT_NO_THROW(RosTopic(std::string(230, 't')));
  EXPECT_VPR_ERROR(ImageTopic("front/"), "camera 'front/' ends with '/'");
  EXPECT_VPR_ERROR(ImageTopic("front camera"), "camera 'front camera' has the character ' '");
}

}  // namespace
}  // namespace vpr::dds
