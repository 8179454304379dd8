// A ROS 2 camera under Eclipse Cyclone DDS (vpr_cyclone_camera, sensor_msgs::msg::dds_::Image_ on
// rt/<camera>/image_raw) feeding the real vpr-extractor (Fast DDS): the two vendors discover each
// other over UDP loopback (Cyclone: deploy/dds/cyclonedds-loopback.xml; Fast DDS:
// deploy/dds/loopback.xml), every 960x540 Gardens Point frame arrives, and each descriptor is the
// library's offline encoding of the same file, with the camera's frame order and header stamps.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>

#include "io/answers_csv.h"
#include "io/image_folder.h"
#include "testing/child_process.h"
#include "testing/dds_endpoints.h"
#include "testing/extractor_fixture.h"
#include "testing/test_support.h"

namespace vpr::extractor_testing {
namespace {

const Millis kTimeout(60000);
constexpr int kImages = 8;

double MsSince(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

class ExtractorCycloneCamera : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string missing = MissingData();
    if (!missing.empty()) GTEST_SKIP() << "needs the shared model and Gardens Point frames: " << missing;
    // The camera reads CYCLONEDDS_URI; children inherit this process's environment.
    ::setenv("CYCLONEDDS_URI", "file://" VPR_CYCLONE_CONFIG, 1);
    vocab_ = &TrainedVocabulary::Get();
    const std::vector<std::string> all = ListImages(GardensPoint("day_left"));
    for (int i = 0; i < kImages; ++i) files_.push_back(all[static_cast<size_t>(5 + 24 * i)]);
  }

  std::vector<std::string> CameraArgs(const std::string& camera, int domain, bool reliable) const {
    std::vector<std::string> args{"--camera", camera, "--domain", std::to_string(domain), "--rate-hz", "5",
                                  "--start-file", start_file_, "--wait-ms", "60000"};
    if (reliable) args.push_back("--reliable");
    args.insert(args.end(), files_.begin(), files_.end());
    return args;
  }

  // Publishes the frames once both sides have matched, waits for their descriptors, stops both
  // processes cleanly and checks the descriptors against the library's encoding of the files.
  void PublishAndCheck(ChildProcess& camera, ChildProcess& extractor, DescriptorSink& sink, const std::string& cam,
                       const std::string& role_label, uint8_t role) {
    // A frame sent before the extractor's writer matched the sink is not lost: it stays in the
    // delivery window until the fake matcher answers it (re-sent after --resend-after-ms).
    ASSERT_TRUE(sink.WaitDiscovery(kTimeout)) << extractor.Output();
    ASSERT_TRUE(std::ofstream(start_file_).good());  // the camera's go signal
    const bool all = sink.BlockFor(kImages, kTimeout);
    EXPECT_EQ(camera.Interrupt(), 0) << camera.Output();
    EXPECT_EQ(extractor.Interrupt(), 0) << extractor.Output();
    const std::string out = extractor.Output();
    const std::vector<uint64_t> c = SummaryCounts(out, cam + " (dds camera, " + role_label + ")");
    ASSERT_EQ(c.size(), 6u) << out;
    std::cout << "[ measured ] cyclone camera -> vpr-extractor, " << kImages << " x 960x540 bgr8 at 5 Hz ("
              << role_label << "): received " << c[0] << ", lost " << c[4] << ", dropped " << c[3] << std::endl;
    ASSERT_TRUE(all) << "only " << sink.Received().size() << " of " << kImages << " descriptors\n"
                     << camera.Output() << out;
    EXPECT_EQ(c, (std::vector<uint64_t>{kImages, kImages, kImages, 0, 0, 0})) << out;

    std::vector<vpr_msgs::msg::Descriptor> got = sink.Received();
    ASSERT_EQ(got.size(), static_cast<size_t>(kImages));
    // Workers may publish out of order; the frame numbers must be the camera's order.
    std::sort(got.begin(), got.end(), [](const auto& a, const auto& b) { return a.frame() < b.frame(); });
    const std::vector<VladDescriptor> expected = vocab_->EncodeFiles(files_);
    for (int i = 0; i < kImages; ++i) {
      const vpr_msgs::msg::Descriptor& d = got[static_cast<size_t>(i)];
      EXPECT_EQ(d.frame(), i);
      EXPECT_EQ(d.header().stamp().sec(), i + 1) << "frame " << i << " is not the camera's image " << i;
      EXPECT_EQ(d.header().stamp().nanosec(), 0u);
      EXPECT_EQ(d.source(), cam);
      EXPECT_EQ(d.kind(), role);
      EXPECT_EQ(d.vocabulary_id(), vocab_->vocabulary.id());
      ExpectSameDescriptor(d, expected[static_cast<size_t>(i)], files_[static_cast<size_t>(i)]);
    }
  }

  vpr::testing::TempDir dir_;
  const std::string start_file_ = dir_.File("go");
  TrainedVocabulary* vocab_ = nullptr;
  std::vector<std::string> files_;
};

std::vector<std::string> ExtractorArgs(const std::string& vocab, const std::string& camera, const std::string& role,
                                       int domain) {
  return {"--vocab", vocab,  "--dds-camera", camera, "--role", role, "--domain", std::to_string(domain),
          "--workers", "2", "--stats-interval-ms", "0"};
}

// The extractor is up first, then a camera with ROS 2's sensor-data QoS (best effort, keep last 5).
TEST_F(ExtractorCycloneCamera, BestEffortCameraStartedLastGivesTheOfflineQueries) {
  const int domain = TestDomain();
  DescriptorSink sink(domain);
  ASSERT_TRUE(sink.UsesProfileTransportsOnly());
  const auto extractor_start = std::chrono::steady_clock::now();
  ChildProcess extractor(VPR_EXTRACTOR_EXE, ExtractorArgs(vocab_->path, "cyc_front", "query", domain));
  ASSERT_TRUE(sink.WaitDiscovery(kTimeout)) << extractor.Output();
  std::cout << "[ measured ] the extractor's descriptor writer matched the sink " << MsSince(extractor_start)
            << " ms after the extractor started" << std::endl;

  const auto start = std::chrono::steady_clock::now();
  ChildProcess camera(VPR_CYCLONE_CAMERA_EXE, CameraArgs("cyc_front", domain, false));
  // Both directions: Cyclone's writer matched Fast DDS's reader, and the extractor's reader matched
  // the Cyclone writer (a best-effort reader drops samples of a writer it has not matched yet).
  ASSERT_TRUE(camera.WaitForOutput("matched 1 reader(s) on rt/cyc_front/image_raw", kTimeout))
      << camera.Output() << extractor.Output();
  ASSERT_TRUE(extractor.WaitForOutput("matched a publisher on rt/cyc_front/image_raw (", kTimeout))
      << camera.Output() << extractor.Output();
  std::cout << "[ measured ] cyclone camera and vpr-extractor matched " << MsSince(start)
            << " ms after the camera started" << std::endl;
  PublishAndCheck(camera, extractor, sink, "cyc_front", "query", vpr_msgs::msg::KIND_QUERY);
}

// The camera is up first (it takes the lowest participant index), reliable, then the extractor
// enrols its frames: discovery works whichever side starts first.
TEST_F(ExtractorCycloneCamera, ReliableCameraStartedFirstGivesTheOfflineReferences) {
  const int domain = TestDomain();
  ChildProcess camera(VPR_CYCLONE_CAMERA_EXE, CameraArgs("cyc_rear", domain, true));
  DescriptorSink sink(domain);
  const auto start = std::chrono::steady_clock::now();
  ChildProcess extractor(VPR_EXTRACTOR_EXE, ExtractorArgs(vocab_->path, "cyc_rear", "reference", domain));
  ASSERT_TRUE(sink.WaitDiscovery(kTimeout)) << extractor.Output();
  const double sink_ms = MsSince(start);
  ASSERT_TRUE(camera.WaitForOutput("matched 1 reader(s) on rt/cyc_rear/image_raw", kTimeout))
      << camera.Output() << extractor.Output();
  const double camera_ms = MsSince(start);
  ASSERT_TRUE(extractor.WaitForOutput("matched a publisher on rt/cyc_rear/image_raw (", kTimeout))
      << camera.Output() << extractor.Output();
  std::cout << "[ measured ] after the extractor started: its descriptor writer matched the sink at " << sink_ms
            << " ms, the cyclone camera matched it at " << camera_ms << " ms, it matched the camera at "
            << MsSince(start) << " ms" << std::endl;
  PublishAndCheck(camera, extractor, sink, "cyc_rear", "reference", vpr_msgs::msg::KIND_ENROL);
}

// Issue 11's live camera from the other vendor: 40 frames at 5 Hz, best effort, as a ROS 2 driver
// sends them; every one answered (the first included), each answer with the header stamp and the
// frame_id the camera wrote (vpr_cyclone_camera: stamp {i + 1, 0}, frame_id "<camera>_optical").
TEST_F(ExtractorCycloneCamera, FortyBestEffortFramesAt5HzAreEachAnsweredWithTheirStampAndFrameId) {
  constexpr int kFrames = 40;
  const int domain = TestDomain();
  DescriptorSink matcher(domain);  // answers like vpr-matcher
  const std::string answers = dir_.File("answers.csv");
  std::vector<std::string> args = ExtractorArgs(vocab_->path, "cyc_live", "query", domain);
  args.insert(args.end(), {"--answers-csv", answers});
  ChildProcess extractor(VPR_EXTRACTOR_EXE, args);
  ASSERT_TRUE(matcher.WaitDiscovery(kTimeout)) << extractor.Output();
  ChildProcess camera(VPR_CYCLONE_CAMERA_EXE,
                      {"--camera", "cyc_live", "--domain", std::to_string(domain), "--rate-hz", "5", "--synthetic",
                       std::to_string(kFrames), "--size", "320x180", "--start-file", start_file_, "--wait-ms", "60000"});
  ASSERT_TRUE(extractor.WaitForOutput("matched a publisher on rt/cyc_live/image_raw (", kTimeout))
      << camera.Output() << extractor.Output();
  ASSERT_TRUE(std::ofstream(start_file_).good());
  const bool all = matcher.BlockFor(kFrames, kTimeout);
  EXPECT_EQ(camera.Interrupt(), 0) << camera.Output();
  EXPECT_EQ(extractor.Interrupt(), 0) << extractor.Output();
  const std::string out = extractor.Output();
  ASSERT_TRUE(all) << "only " << matcher.Received().size() << " of " << kFrames << " frames\n" << camera.Output() << out;
  EXPECT_NE(out.find("cyc_live queries: answered 40, rejected 0, unconfirmed 0, failed 0"), std::string::npos) << out;
  const std::vector<AnswerRecord> rows = ReadAnswersCsv(answers);
  ASSERT_EQ(rows.size(), static_cast<size_t>(kFrames)) << out;
  for (int i = 0; i < kFrames; ++i) {
    EXPECT_EQ(rows[i].frame, i);
    EXPECT_TRUE(rows[i].answered) << "frame " << i << ": " << rows[i].error;
    EXPECT_EQ(rows[i].stamp_ns, (i + 1) * 1000000000LL) << "frame " << i;
    EXPECT_EQ(rows[i].frame_id, "cyc_live_optical") << "frame " << i;
  }
}

}  // namespace
}  // namespace vpr::extractor_testing
