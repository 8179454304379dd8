// vpr-extractor's command line (extractor/extractor_flags.h) parsed in process: the inputs keep
// their order and tags on the command line and in a config file, missing inputs are usage errors,
// and the switches take values.
#include "extractor/extractor_flags.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "testing/command_line_testing.h"
#include "testing/test_support.h"

namespace vpr::extractor {
namespace {

class ExtractorFlags : public ::testing::Test {
 protected:
  void SetUp() override {
    vocab_ = dir_.Write("v.vocab", "not read while parsing");
    video_ = dir_.Write("run.mp4", "");
    std::filesystem::create_directories(dir_.File("day_left"));
    std::filesystem::create_directories(dir_.File("night"));
  }
  // Parses `args` into fresh options; throws UsageError like the executable's exit 2.
  ExtractorOptions Parse(std::vector<std::string> args) {
    return vpr::testing::ParseFlags("vpr-extractor", &AddExtractorFlags, std::move(args));
  }
  std::string Error(std::vector<std::string> args) {
    return vpr::testing::UsageErrorOf([&] { Parse(std::move(args)); });
  }

  vpr::testing::TempDir dir_;
  std::string vocab_, video_;
};

TEST_F(ExtractorFlags, InputsKeepTheirOrderAmongOtherFlags) {
  const ExtractorOptions o = Parse({"--vocab",
                                    vocab_,
                                    "--images",
                                    dir_.File("day_left") + "/",
                                    "--role",
                                    "query",
                                    "--queue",
                                    "5",
                                    "--video=" + video_,
                                    "--source",
                                    "drive",
                                    "--workers",
                                    "3",
                                    "--dds-camera",
                                    "front",
                                    "--role=query",
                                    "--source",
                                    "cam",
                                    "--domain",
                                    "7"});
  ASSERT_EQ(o.inputs.size(), 3u);
  EXPECT_EQ(o.inputs[0].Label(), "day_left (folder, query)");
  EXPECT_EQ(o.inputs[1].Label(), "drive (video, reference)");
  EXPECT_EQ(o.inputs[1].location, video_);
  EXPECT_EQ(o.inputs[2].Label(), "cam (dds camera, query)");
  EXPECT_EQ(o.queue, 5);
  EXPECT_EQ(o.workers, 3);
  EXPECT_EQ(o.dds.domain, 7);
  EXPECT_EQ(o.vocab, vocab_);
}

TEST_F(ExtractorFlags, ExitWhenDoneTakesAValue) {
  EXPECT_TRUE(Parse({"--vocab", vocab_, "--images", dir_.File("night"), "--exit-when-done"}).exit_when_done);
  EXPECT_FALSE(Parse({"--vocab", vocab_, "--images", dir_.File("night"), "--exit-when-done=false"}).exit_when_done);
  EXPECT_EQ(Error({"--vocab", vocab_, "--images", dir_.File("night"), "--exit-when-don"}),
            "unknown option --exit-when-don (did you mean --exit-when-done?)");
}

TEST_F(ExtractorFlags, DeliveryFlagsLandInTheirFields) {
  const std::string night = dir_.File("night");
  const ExtractorOptions d = Parse({"--vocab", vocab_, "--images", night});
  EXPECT_EQ(d.max_in_flight, 128);
  EXPECT_EQ(d.resend_after_ms, 2000);
  EXPECT_FALSE(d.allow_duplicates);
  EXPECT_EQ(d.not_stored_file, "");
  const ExtractorOptions o = Parse({"--vocab", vocab_, "--images", night, "--max-in-flight", "4", "--resend-after-ms",
                                    "250", "--allow-duplicates", "--not-stored", dir_.File("missing.csv"),
                                    "--finish-timeout-ms", "700"});
  EXPECT_EQ(o.max_in_flight, 4);
  EXPECT_EQ(o.resend_after_ms, 250);
  EXPECT_TRUE(o.allow_duplicates);
  EXPECT_EQ(o.not_stored_file, dir_.File("missing.csv"));
  EXPECT_EQ(o.finish_timeout_ms, 700);
  EXPECT_EQ(Error({"--vocab", vocab_, "--images", night, "--max-in-flight", "0"}),
            "--max-in-flight must be >= 1, got 0");
  EXPECT_EQ(Error({"--vocab", vocab_, "--images", night, "--resend-after-ms", "0"}),
            "--resend-after-ms must be >= 1, got 0");
  EXPECT_EQ(Error({"--vocab", vocab_, "--images", night, "--not-stored", "/nonexistent/dir/x.csv"}),
            "--not-stored: folder '/nonexistent/dir' does not exist");
}

TEST_F(ExtractorFlags, MapRoleEnrolAndStatusFlags) {
  const std::string night = dir_.File("night");
  const ExtractorOptions d = Parse({"--vocab", vocab_, "--images", night});
  EXPECT_FALSE(d.enrol_new_only);
  EXPECT_EQ(d.status_period_ms, 1000);
  const ExtractorOptions o = Parse({"--vocab", vocab_, "--images", night, "--role", "map", "--enrol", "new-only",
                                    "--status-period-ms", "250"});
  EXPECT_EQ(o.inputs[0].role, Role::kMap);
  EXPECT_TRUE(o.enrol_new_only);
  EXPECT_EQ(o.status_period_ms, 250);
  EXPECT_FALSE(Parse({"--vocab", vocab_, "--images", night, "--role", "map", "--enrol", "all"}).enrol_new_only);
  EXPECT_NE(Error({"--vocab", vocab_, "--images", night, "--role", "map", "--enrol", "some"}).find("--enrol"),
            std::string::npos);
  EXPECT_EQ(Error({"--vocab", vocab_, "--dds-camera", "front"}),
            "--dds-camera front is a live camera: choose its role with --role after it: reference (enrol every "
            "frame), query (localise only) or map (localise, and enrol the frames: --enrol all|new-only)");
  EXPECT_EQ(Error({"--vocab", vocab_, "--images", night, "--status-period-ms", "-1"}),
            "--status-period-ms must be in [0, 3600000] (0 = no status), got -1");
}

TEST_F(ExtractorFlags, MetricsAreOffByDefaultAndTheirFlagsAreChecked) {
  const std::string night = dir_.File("night");
  const ExtractorOptions d = Parse({"--vocab", vocab_, "--images", night});
  EXPECT_EQ(d.metrics.port, 0);
  EXPECT_EQ(d.metrics.bind, "127.0.0.1");
  const ExtractorOptions o =
      Parse({"--vocab", vocab_, "--images", night, "--metrics-port", "9465", "--metrics-bind", "0.0.0.0"});
  EXPECT_EQ(o.metrics.port, 9465);
  EXPECT_EQ(o.metrics.bind, "0.0.0.0");
  EXPECT_EQ(Error({"--vocab", vocab_, "--images", night, "--metrics-port", "70000"}),
            "--metrics-port: 70000 is outside 0..65535");
  EXPECT_EQ(Error({"--vocab", vocab_, "--images", night, "--metrics-bind", ""}),
            "--metrics-bind is empty (an address such as 127.0.0.1 or 0.0.0.0)");
}

TEST_F(ExtractorFlags, UsageErrorsNameTheFlag) {
  EXPECT_EQ(Error({"--images", dir_.File("night")}), "missing required flag --vocab");
  EXPECT_EQ(Error({"--vocab", vocab_, "--images", "/nonexistent"}), "--images: folder '/nonexistent' not found");
  EXPECT_EQ(Error({"--vocab", vocab_, "--role", "query", "--images", dir_.File("night")}),
            "--role query comes before any input; put it after the --images/--video/--camera-device/--dds-camera/"
            "--dds-topic it tags");
  EXPECT_EQ(Error({"--vocab", vocab_, "--images", dir_.File("night"), "--domain", "250"}),
            "--domain: 250 is outside 0..232");
  EXPECT_EQ(Error({"--vocab", vocab_, "--images", dir_.File("night"), "--worker", "2"}),
            "unknown option --worker (did you mean --workers?)");
  EXPECT_EQ(Error({"--vocab", vocab_}),
            "no input: give --images DIR, --video FILE, --camera-device N, --dds-camera NAME or --dds-topic TOPIC");
  EXPECT_EQ(Error({"--vocab", vocab_, "--dds-camera", "front", "--transport", "theora"}),
            "--transport must be 'raw' (sensor_msgs/Image) or 'compressed' (sensor_msgs/CompressedImage), got 'theora'");
  EXPECT_EQ(Error({"--vocab", vocab_, "--images", dir_.File("night"), "--transport", "compressed"}),
            "--transport compressed applies to --dds-camera and --dds-topic inputs, not to --images " +
                dir_.File("night"));
  EXPECT_EQ(Error({"--vocab", vocab_, "--dds-topic", "/zed/left/", "--role", "query"}),
            "--dds-topic: topic '/zed/left/' ends with '/'");
  EXPECT_EQ(Error({"--vocab", vocab_, "--dds-camera", "front-left"}),
            "--dds-camera: camera 'front-left' has the character '-' (ROS 2 names are letters, digits and '_' "
            "separated by '/')");
  EXPECT_EQ(Error({"--vocab", vocab_, "--dds-camera", "front", "--max-rate", "-1"}),
            "--max-rate takes frames per second, a number in [0, 1e6] (0 = every frame), got '-1'");
  EXPECT_EQ(Error({"--vocab", vocab_, "--dds-camera", "front", "--max-rate", "1Hz"}),
            "--max-rate takes frames per second, a number in [0, 1e6] (0 = every frame), got '1Hz'");
  EXPECT_EQ(Error({"--vocab", vocab_, "--dds-camera", "a", "--role", "query", "--dds-topic", "/a", "--role", "query"}),
            "inputs 'a' and '/a' both have source id 'a'; give one of them --source ID");
  EXPECT_EQ(Error({"--vocab", vocab_, "--images", dir_.File("night"), "--namespace", "fleet-1"}),
            "--namespace: namespace 'fleet-1' has the character '-' (ROS 2 names are letters, digits and '_' separated "
            "by '/')");
}

// The ROS 2 input modifiers land in the input before them; --namespace in the DDS options.
TEST_F(ExtractorFlags, TransportMaxRateAndNamespaceLandInTheirFields) {
  const ExtractorOptions o =
      Parse({"--vocab", vocab_, "--dds-topic", "/zed/left/image_rect_color", "--max-rate", "1.5", "--role", "query",
             "--dds-camera", "/rear", "--transport", "compressed", "--role", "reference", "--namespace",
             "/fleet/robot1"});
  ASSERT_EQ(o.inputs.size(), 2u);
  EXPECT_EQ(o.inputs[0].kind, InputKind::kDdsTopic);
  EXPECT_EQ(o.inputs[0].DdsTopic(), "rt/zed/left/image_rect_color");
  EXPECT_EQ(o.inputs[0].transport, Transport::kRaw);
  EXPECT_DOUBLE_EQ(o.inputs[0].max_rate_hz, 1.5);
  EXPECT_EQ(o.inputs[0].Label(), "zed/left/image_rect_color (dds topic, query)");
  EXPECT_EQ(o.inputs[1].DdsTopic(), "rt/rear/image_raw/compressed");
  EXPECT_EQ(o.inputs[1].transport, Transport::kCompressed);
  EXPECT_DOUBLE_EQ(o.inputs[1].max_rate_hz, 0);
  EXPECT_EQ(o.inputs[1].SourceId(), "rear");
  EXPECT_EQ(o.dds.topic_namespace, "/fleet/robot1");
}

TEST_F(ExtractorFlags, AConfigFileCarriesTheInputsInFileOrder) {
  const std::string file = dir_.Write("extractor.toml", "vocab = \"" + vocab_ +
                                                            "\"\n"
                                                            "dds-camera = \"front\"\n"
                                                            "source = \"robot1-front\"\n"
                                                            "role = \"query\"\n"
                                                            "images = \"" +
                                                            dir_.File("night") +
                                                            "\"\n"
                                                            "dds-camera = \"rear\"\n"
                                                            "role = \"query\"\n"
                                                            "queue = 4\n");
  const ExtractorOptions o = Parse({"--config", file});
  ASSERT_EQ(o.inputs.size(), 3u);
  EXPECT_EQ(o.inputs[0].Label(), "robot1-front (dds camera, query)");
  EXPECT_EQ(o.inputs[1].Label(), "night (folder, reference)");
  EXPECT_EQ(o.inputs[2].Label(), "rear (dds camera, query)");
  EXPECT_EQ(o.queue, 4);
  // Inputs on the command line replace the file's, all of them.
  const ExtractorOptions p = Parse({"--config", file, "--images", dir_.File("day_left"), "--role", "query"});
  ASSERT_EQ(p.inputs.size(), 1u);
  EXPECT_EQ(p.inputs[0].Label(), "day_left (folder, query)");
  EXPECT_EQ(p.queue, 4);
  // A config file's input is checked like one on the command line.
  const std::string bad = dir_.Write("bad.toml", "vocab = \"" + vocab_ + "\"\nimages = \"/nonexistent\"\n");
  EXPECT_EQ(Error({"--config", bad}), "--images: folder '/nonexistent' not found");
  const std::string early = dir_.Write("early.toml", "vocab = \"" + vocab_ + "\"\nrole = \"query\"\nimages = \"x\"\n");
  EXPECT_NE(Error({"--config", early}).find("--role query comes before any input"), std::string::npos);
}

}  // namespace
}  // namespace vpr::extractor
