// The extractor's options: inputs in order with their --source/--role (InputsInOrder), and the
// checks that reject a wrong combination before anything is loaded. The command line and config
// file that feed them are in extractor_flags_test.cc.
#include "extractor/extractor_options.h"

#include <gtest/gtest.h>

#include "testing/test_support.h"

namespace vpr::extractor {
namespace {

// "--images", "a", "--role", "query" -> InputsInOrder({{"images", "a"}, {"role", "query"}}).
std::vector<InputOptions> Parse(const std::vector<std::string>& words) {
  std::vector<std::pair<std::string, std::string>> flags;
  for (size_t i = 0; i + 1 < words.size(); i += 2) flags.emplace_back(words[i].substr(2), words[i + 1]);
  return InputsInOrder(flags);
}

TEST(ExtractorOptions, InputsKeepTheirOrderAndTags) {
  const auto in = Parse({"--images", "/data/day_left/", "--role", "query", "--video", "run.mp4", "--source", "drive",
                         "--dds-camera", "front", "--camera-device", "0", "--role", "query", "--source", "cam"});
  ASSERT_EQ(in.size(), 4u);
  EXPECT_EQ(in[0].kind, InputKind::kImageFolder);
  EXPECT_EQ(in[0].SourceId(), "day_left");  // folder name, trailing slash ignored
  EXPECT_EQ(in[0].role, Role::kQuery);
  EXPECT_EQ(in[1].kind, InputKind::kVideoFile);
  EXPECT_EQ(in[1].location, "run.mp4");
  EXPECT_EQ(in[1].SourceId(), "drive");
  EXPECT_EQ(in[1].role, Role::kReference);
  EXPECT_EQ(in[2].kind, InputKind::kDdsCamera);
  EXPECT_EQ(in[2].SourceId(), "front");
  EXPECT_TRUE(in[2].live());
  EXPECT_EQ(in[3].kind, InputKind::kCameraDevice);
  EXPECT_EQ(in[3].SourceId(), "cam");
  EXPECT_EQ(in[3].role, Role::kQuery);
  EXPECT_EQ(in[3].Label(), "cam (camera device, query)");
}

TEST(ExtractorOptions, DefaultSourceIds) {
  const auto in = Parse({"--video", "/v/walk.mkv", "--camera-device", "2", "--dds-camera", "/front", "--dds-topic",
                         "/zed/left/image_rect_color"});
  EXPECT_EQ(in[0].SourceId(), "walk");
  EXPECT_EQ(in[1].SourceId(), "camera2");
  EXPECT_EQ(in[2].SourceId(), "front") << "the camera without its leading slash";
  EXPECT_EQ(in[3].SourceId(), "zed/left/image_rect_color") << "the topic as ROS 2 tools print it, less the slash";
}

// A camera's topic by transport; a topic is read as named, whatever the transport.
TEST(ExtractorOptions, DdsTopicsFollowTheTransport) {
  const auto in = Parse({"--dds-camera", "/front", "--dds-camera", "rear", "--transport", "compressed", "--dds-topic",
                         "/zed/left/image_rect_color", "--dds-topic", "zed/left/image_rect_color/compressed",
                         "--transport", "compressed"});
  EXPECT_EQ(in[0].DdsTopic(), "rt/front/image_raw");
  EXPECT_EQ(in[1].DdsTopic(), "rt/rear/image_raw/compressed");
  EXPECT_EQ(in[2].DdsTopic(), "rt/zed/left/image_rect_color");
  EXPECT_EQ(in[3].DdsTopic(), "rt/zed/left/image_rect_color/compressed");
  EXPECT_EQ(in[3].transport, Transport::kCompressed);
  for (const auto& i : in) EXPECT_TRUE(i.live() && i.dds());
  EXPECT_VPR_ERROR(Parse({"--video", "v.mp4", "--max-rate", "1"}), "--max-rate 1 applies to --dds-camera and --dds-topic");
  EXPECT_VPR_ERROR(Parse({"--dds-camera", "a", "--transport", "raw", "--transport", "raw"}), "--transport given twice");
}

TEST(ExtractorOptions, TagBeforeAnyInputOrTwiceIsRefused) {
  EXPECT_VPR_ERROR(Parse({"--role", "query", "--images", "d"}), "--role query comes before any input");
  EXPECT_VPR_ERROR(Parse({"--images", "d", "--source", "a", "--source", "b"}), "--source given twice");
  EXPECT_VPR_ERROR(Parse({"--images", "d", "--role", "enrol"}),
                   "--role must be 'reference', 'query' or 'map', got 'enrol'");
}

TEST(ExtractorOptions, MapRoleAndALiveCameraMustChooseItsRole) {
  ExtractorOptions o;
  o.vocab = "v.vocab";
  o.inputs = Parse({"--images", "a", "--role", "map", "--dds-camera", "front", "--role", "map"});
  EXPECT_EQ(o.inputs[0].role, Role::kMap);
  EXPECT_EQ(o.inputs[1].Label(), "front (dds camera, map)");
  o.enrol_new_only = true;
  o.answers_csv = "answers.csv";  // map answers are written like queries'
  EXPECT_NO_THROW(o.Check());
  EXPECT_TRUE(o.HasRole(Role::kMap));
  EXPECT_FALSE(o.HasQueries());
  // Folders and videos default to reference; a live camera has no default.
  o.inputs = Parse({"--images", "a", "--dds-camera", "front"});
  o.answers_csv.clear();
  o.enrol_new_only = false;
  EXPECT_EQ(o.inputs[0].role, Role::kReference);
  EXPECT_VPR_ERROR(o.Check(), "--dds-camera front is a live camera: choose its role with --role after it: reference "
                              "(enrol every frame), query (localise only) or map");
  o.inputs = Parse({"--camera-device", "0"});
  EXPECT_VPR_ERROR(o.Check(), "--camera-device 0 is a live camera: choose its role");
  o.inputs = Parse({"--camera-device", "0", "--role", "reference"});
  EXPECT_NO_THROW(o.Check()) << "an explicit reference role is accepted";
  o.enrol_new_only = true;
  EXPECT_VPR_ERROR(o.Check(), "--enrol new-only needs at least one input with --role map");
}

ExtractorOptions Valid() {
  ExtractorOptions o;
  o.vocab = "v.vocab";
  o.inputs = Parse({"--images", "a", "--images", "b", "--role", "query"});
  return o;
}

TEST(ExtractorOptions, CheckAcceptsAValidSet) { EXPECT_NO_THROW(Valid().Check()); }

TEST(ExtractorOptions, CheckNamesTheWrongFlag) {
  auto o = Valid();
  o.vocab.clear();
  EXPECT_VPR_ERROR(o.Check(), "--vocab");
  o = Valid();
  o.inputs.clear();
  EXPECT_VPR_ERROR(o.Check(), "no input");
  o = Valid();
  o.queue = 0;
  EXPECT_VPR_ERROR(o.Check(), "--queue");
  o = Valid();
  o.workers = -1;
  EXPECT_VPR_ERROR(o.Check(), "--workers");
  o = Valid();
  EXPECT_EQ(o.max_pixels, 50000000);
  o.max_pixels = 0;
  EXPECT_VPR_ERROR(o.Check(), "--max-pixels must be at least 1, got 0");
  o = Valid();
  o.dds.domain = 300;
  EXPECT_VPR_ERROR(o.Check(), "domain");
  o = Valid();
  o.exclude_recent_frames = -1;
  EXPECT_VPR_ERROR(o.Check(), "--exclude-recent-frames must be >= 0");
  o = Valid();
  o.exclude_recent_seconds = -0.5;
  EXPECT_VPR_ERROR(o.Check(), "--exclude-recent-seconds must be in [0, 9e9)");
  o.exclude_recent_seconds = 2.5;
  EXPECT_NO_THROW(o.Check());
}

TEST(ExtractorOptions, DuplicateSourceIdsAreRefused) {
  auto o = Valid();
  o.inputs = Parse({"--images", "/x/day", "--images", "/y/day"});
  EXPECT_VPR_ERROR(o.Check(), "both have source id 'day'");
  o.inputs[1].source = "day2";
  EXPECT_NO_THROW(o.Check());
}

TEST(ExtractorOptions, ExitWhenDoneNeedsFiniteInputs) {
  auto o = Valid();
  o.exit_when_done = true;
  EXPECT_NO_THROW(o.Check());
  o.inputs = Parse({"--images", "a", "--dds-camera", "front", "--role", "query"});
  EXPECT_VPR_ERROR(o.Check(), "--exit-when-done");
}

TEST(ExtractorOptions, AnswersCsvNeedsQueries) {
  auto o = Valid();
  o.answers_csv = "answers.csv";
  EXPECT_NO_THROW(o.Check());
  o.inputs = Parse({"--images", "a"});
  EXPECT_VPR_ERROR(o.Check(), "--answers-csv", "--role query or --role map");
}

TEST(ExtractorOptions, CameraDeviceMustBeANumber) {
  auto o = Valid();
  o.inputs = Parse({"--camera-device", "/dev/video0", "--role", "query"});
  EXPECT_VPR_ERROR(o.Check(), "device number");
}

}  // namespace
}  // namespace vpr::extractor
