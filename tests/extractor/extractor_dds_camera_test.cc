// vpr-extractor as a separate process fed by a ROS 2 camera over loopback DDS (sensor_msgs/Image on
// rt/<camera>/image_raw and, with --transport compressed, CompressedImage on .../compressed): each
// good image gives the library's offline descriptor of the same pixels, with the sample's index on
// its topic as frame and the header stamp; malformed samples are counted and skipped and the next
// good one still gets through.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <memory>
#include <set>
#include <thread>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "io/answers_csv.h"
#include "io/image_folder.h"
#include "testing/child_process.h"
#include "testing/dds_endpoints.h"
#include "testing/extractor_fixture.h"
#include "testing/test_support.h"

namespace vpr::extractor_testing {
namespace {

const Millis kTimeout(60000);

std_msgs::msg::Header Header(int32_t sec, uint32_t nanosec) {
  std_msgs::msg::Header h;
  h.stamp().sec(sec);
  h.stamp().nanosec(nanosec);
  h.frame_id("test_camera_optical");
  return h;
}

// A bgr8 sample of `bgr` with `padding` extra bytes per row.
sensor_msgs::msg::Image RawImage(const cv::Mat& bgr, int32_t sec, uint32_t padding = 0) {
  sensor_msgs::msg::Image m;
  m.header(Header(sec, 250));
  m.width(bgr.cols);
  m.height(bgr.rows);
  m.encoding("bgr8");
  m.step(bgr.cols * 3 + padding);
  std::vector<uint8_t> data(static_cast<size_t>(m.step()) * bgr.rows, 0xAB);
  for (int r = 0; r < bgr.rows; ++r) std::memcpy(data.data() + r * m.step(), bgr.ptr(r), bgr.cols * 3);
  m.data(std::move(data));
  return m;
}

sensor_msgs::msg::CompressedImage CompressedImage(const std::vector<uint8_t>& bytes, const std::string& format,
                                                  int32_t sec) {
  sensor_msgs::msg::CompressedImage m;
  m.header(Header(sec, 0));
  m.format(format);
  m.data(bytes);
  return m;
}

class ExtractorDdsCamera : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string missing = MissingData();
    if (!missing.empty()) GTEST_SKIP() << "needs the shared model and Gardens Point frames: " << missing;
    vocab_ = &TrainedVocabulary::Get();
    const std::vector<std::string> frames = ListImages(GardensPoint("day_left"));
    for (int i : {10, 60, 110, 160}) {
      cv::Mat small;
      cv::resize(cv::imread(frames[i], cv::IMREAD_COLOR), small, cv::Size(480, 270), 0, 0, cv::INTER_AREA);
      images_.push_back(small);
    }
  }
  TrainedVocabulary* vocab_ = nullptr;
  std::vector<cv::Mat> images_;
};

// One input per transport on the same camera (a leading slash on the second): raw frames 0 good,
// 1 bad step, 2 unknown encoding, 3 good with padded rows; compressed frames 0 png, 1 corrupt jpeg,
// 2 jpeg. Each input numbers its own topic's samples.
TEST_F(ExtractorDdsCamera, GoodSamplesGiveTheOfflineDescriptorsMalformedOnesAreCountedAndSkipped) {
  const int domain = TestDomain();
  DescriptorSink sink(domain);
  CameraPublisher camera(domain, "test_cam");
  ChildProcess extractor(VPR_EXTRACTOR_EXE, {"--vocab", vocab_->path, "--dds-camera", "test_cam", "--role", "query",
                                             "--dds-camera", "/test_cam", "--transport", "compressed", "--source",
                                             "test_cam_c", "--role", "query", "--domain", std::to_string(domain),
                                             "--workers", "2", "--stats-interval-ms", "0"});
  // Discovery both ways: our writers see its readers, and its readers report our writers matched
  // (a best-effort reader drops samples of a writer it has not matched yet).
  ASSERT_TRUE(camera.WaitDiscovery(kTimeout)) << extractor.Output();
  ASSERT_TRUE(sink.WaitDiscovery(kTimeout)) << extractor.Output();
  ASSERT_TRUE(extractor.WaitForOutput("matched a publisher on rt/test_cam/image_raw ", kTimeout)) << extractor.Output();
  ASSERT_TRUE(extractor.WaitForOutput("matched a publisher on rt/test_cam/image_raw/compressed", kTimeout))
      << extractor.Output();

  std::vector<uint8_t> png, jpeg;
  ASSERT_TRUE(cv::imencode(".png", images_[1], png));
  ASSERT_TRUE(cv::imencode(".jpg", images_[3], jpeg));
  // Waiting for each good one's descriptor before the next topic keeps the order of arrival.
  auto raw0 = RawImage(images_[0], 100);
  ASSERT_TRUE(camera.Publish(raw0));
  ASSERT_TRUE(sink.BlockFor(1, kTimeout)) << extractor.Output();
  auto png0 = CompressedImage(png, "png", 101);
  ASSERT_TRUE(camera.Publish(png0));
  ASSERT_TRUE(sink.BlockFor(2, kTimeout)) << extractor.Output();
  auto bad_step = RawImage(images_[2], 102);
  bad_step.step(bad_step.width() * 3 - 1);
  ASSERT_TRUE(camera.Publish(bad_step));
  auto unknown = RawImage(images_[2], 103);
  unknown.encoding("32FC1");
  ASSERT_TRUE(camera.Publish(unknown));
  auto padded3 = RawImage(images_[2], 104, 8);
  ASSERT_TRUE(camera.Publish(padded3));
  ASSERT_TRUE(sink.BlockFor(3, kTimeout)) << extractor.Output();
  auto corrupt = CompressedImage({0xff, 0xd8, 0xff, 0x00, 0x01, 0x02}, "jpeg", 105);
  ASSERT_TRUE(camera.Publish(corrupt));
  auto jpeg2 = CompressedImage(jpeg, "jpeg", 106);
  ASSERT_TRUE(camera.Publish(jpeg2));
  ASSERT_TRUE(sink.BlockFor(4, kTimeout)) << extractor.Output();

  EXPECT_EQ(extractor.Interrupt(), 0) << extractor.Output();
  const std::vector<vpr_msgs::msg::Descriptor> got = sink.Received();
  ASSERT_EQ(got.size(), 4u);
  // Expected: the library on the very pixels the extractor got (PNG is lossless; the JPEG is decoded
  // here by OpenCV as it is there).
  const cv::Mat jpeg_decoded = cv::imdecode(jpeg, cv::IMREAD_COLOR);
  struct Expected {
    std::string source;
    int64_t frame;
    int32_t sec;
    uint32_t nanosec;
    VladDescriptor descriptor;
  };
  const std::vector<Expected> expected = {{"test_cam", 0, 100, 250, vocab_->Encode(images_[0])},
                                          {"test_cam_c", 0, 101, 0, vocab_->Encode(images_[1])},
                                          {"test_cam", 3, 104, 250, vocab_->Encode(images_[2])},
                                          {"test_cam_c", 2, 106, 0, vocab_->Encode(jpeg_decoded)}};
  for (size_t i = 0; i < expected.size(); ++i) {
    const vpr_msgs::msg::Descriptor& d = got[i];
    EXPECT_EQ(d.source(), expected[i].source);
    EXPECT_EQ(d.frame(), expected[i].frame);
    EXPECT_EQ(d.kind(), vpr_msgs::msg::KIND_QUERY);
    EXPECT_EQ(d.vocabulary_id(), vocab_->vocabulary.id());
    EXPECT_EQ(d.header().stamp().sec(), expected[i].sec);
    EXPECT_EQ(d.header().stamp().nanosec(), expected[i].nanosec);
    EXPECT_EQ(d.header().frame_id(), "test_camera_optical") << "the camera header's frame_id is carried";
    ExpectSameDescriptor(d, expected[i].descriptor, expected[i].source + " frame " + std::to_string(expected[i].frame));
  }
  const std::string out = extractor.Output();
  EXPECT_NE(out.find("subscribed to rt/test_cam/image_raw (sensor_msgs/Image)"), std::string::npos) << out;
  EXPECT_NE(out.find("subscribed to rt/test_cam/image_raw/compressed (sensor_msgs/CompressedImage)"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("source test_cam frame 1: skipped: step 1439 < width 480"), std::string::npos) << out;
  EXPECT_NE(out.find("source test_cam frame 2: skipped: unsupported encoding '32FC1'"), std::string::npos) << out;
  EXPECT_NE(
      out.find("source test_cam_c frame 1: skipped: compressed image (format 'jpeg', 6 bytes): JPEG header unreadable"),
      std::string::npos)
      << out;
  EXPECT_NE(out.find("test_cam (dds camera, query): received 4, encoded 2, published 2, dropped 0, lost 0, failed 2, "
                     "skipped 0"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("test_cam_c (dds camera, query): received 3, encoded 2, published 2, dropped 0, lost 0, failed 1, "
                     "skipped 0"),
            std::string::npos)
      << out;
}


// Issue 11 section 2: a ROS 2-style camera (bgr8, best effort, 5 Hz) that publishes before the
// extractor's client has found any matcher. The first frame waits in the delivery window (bounded)
// instead of failing with "no matcher answered within 0 ms", and every one of the 40 is answered.
TEST_F(ExtractorDdsCamera, EveryLiveFrameIsAnsweredTheFirstIncludedThoughNoMatcherWasThereYet) {
  const int domain = TestDomain();
  vpr::testing::TempDir tmp;
  const std::string answers = tmp.File("answers.csv");
  CameraPublisher camera(domain, "live_cam", /*reliable=*/false);
  ChildProcess extractor(VPR_EXTRACTOR_EXE, {"--vocab", vocab_->path, "--dds-camera", "live_cam", "--role", "query",
                                             "--domain", std::to_string(domain), "--workers", "2",
                                             "--stats-interval-ms", "0", "--answers-csv", answers});
  // A best-effort reader drops samples of a writer it has not matched yet: publish once it has (the
  // raw topic only: --transport raw by default).
  ASSERT_TRUE(camera.WaitDiscovery(kTimeout, 1, 0)) << extractor.Output();
  ASSERT_TRUE(extractor.WaitForOutput("matched a publisher on rt/live_cam/image_raw ", kTimeout)) << extractor.Output();

  constexpr int kFrames = 40;
  std::vector<cv::Mat> small(4);
  for (int i = 0; i < 4; ++i) cv::resize(images_[i], small[i], cv::Size(320, 180), 0, 0, cv::INTER_AREA);
  std::unique_ptr<DescriptorSink> matcher;  // none on the domain when frame 0 is published
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < kFrames; ++i) {
    std::this_thread::sleep_until(start + std::chrono::milliseconds(200 * i));  // 5 Hz
    auto m = RawImage(small[i % 4], 200 + i);
    ASSERT_TRUE(camera.Publish(m));
    if (i == 0) matcher = std::make_unique<DescriptorSink>(domain);
  }
  ASSERT_TRUE(matcher->BlockFor(kFrames, kTimeout)) << extractor.Output();
  // SIGINT: the extractor waits for the answers still due, then writes them.
  EXPECT_EQ(extractor.Interrupt(), 0) << extractor.Output();
  const std::string out = extractor.Output();
  EXPECT_EQ(out.find("not published"), std::string::npos) << out;
  EXPECT_NE(out.find("live_cam (dds camera, query): received 40, encoded 40, published 40, dropped 0, lost 0, failed 0"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("live_cam queries: answered 40, rejected 0, unconfirmed 0, failed 0"), std::string::npos) << out;
  const std::vector<AnswerRecord> rows = ReadAnswersCsv(answers);
  ASSERT_EQ(rows.size(), static_cast<size_t>(kFrames));
  for (int i = 0; i < kFrames; ++i) {
    EXPECT_EQ(rows[i].frame, i);
    EXPECT_TRUE(rows[i].answered) << "frame " << i << ": " << rows[i].error;
    EXPECT_EQ(rows[i].stamp_ns, (200 + i) * 1000000000LL + 250) << "frame " << i << ": the header stamp it was sent with";
    EXPECT_EQ(rows[i].frame_id, "test_camera_optical");
  }
}

TEST_F(ExtractorDdsCamera, OverloadDropsFramesAndCountsEveryDrop) {
  const int domain = TestDomain();
  DescriptorSink sink(domain);
  CameraPublisher camera(domain, "burst_cam");
  // One worker and room for one waiting frame: a burst must overflow.
  ChildProcess extractor(VPR_EXTRACTOR_EXE, {"--vocab", vocab_->path, "--dds-camera", "burst_cam", "--role",
                                             "reference", "--domain",
                                             std::to_string(domain), "--workers", "1", "--queue", "1",
                                             "--stats-interval-ms", "200"});
  ASSERT_TRUE(camera.WaitDiscovery(kTimeout, 1, 0)) << extractor.Output();
  ASSERT_TRUE(sink.WaitDiscovery(kTimeout)) << extractor.Output();
  ASSERT_TRUE(extractor.WaitForOutput("matched a publisher on rt/burst_cam/image_raw ", kTimeout)) << extractor.Output();

  constexpr int kBurst = 30;
  std::vector<cv::Mat> small(3);
  for (int i = 0; i < 3; ++i) cv::resize(images_[i], small[i], cv::Size(320, 180), 0, 0, cv::INTER_AREA);
  for (int i = 0; i < kBurst; ++i) {
    auto m = RawImage(small[i % 3], 1000 + i);
    ASSERT_TRUE(camera.Publish(m));
  }
  // The periodic line reports every sample once it has arrived.
  ASSERT_TRUE(extractor.WaitForOutput("burst_cam (dds camera, reference): received 30,", kTimeout))
      << extractor.Output();
  EXPECT_EQ(extractor.Interrupt(), 0) << extractor.Output();

  const std::string out = extractor.Output();
  const std::vector<uint64_t> c = SummaryCounts(out, "burst_cam (dds camera, reference)");
  ASSERT_EQ(c.size(), 6u) << out;
  const uint64_t received = c[0], encoded = c[1], published = c[2], dropped = c[3], lost = c[4], failed = c[5];
  EXPECT_EQ(received, static_cast<uint64_t>(kBurst));
  EXPECT_EQ(lost, 0u);
  EXPECT_EQ(failed, 0u);
  EXPECT_GT(dropped, 0u) << out;
  EXPECT_EQ(encoded + dropped, received) << out;  // every frame is accounted for
  EXPECT_EQ(published, encoded);
  EXPECT_NE(out.find("dropped in the last"), std::string::npos) << out;

  // What was not dropped arrived, each the offline encoding of the image its frame number names.
  ASSERT_TRUE(sink.BlockFor(published, kTimeout));
  const std::vector<vpr_msgs::msg::Descriptor> got = sink.Received();
  EXPECT_EQ(got.size(), published);
  std::vector<VladDescriptor> expected;
  for (const cv::Mat& m : small) expected.push_back(vocab_->Encode(m));
  std::set<int64_t> frames;
  for (const auto& d : got) {
    ASSERT_GE(d.frame(), 0);
    ASSERT_LT(d.frame(), kBurst);
    EXPECT_TRUE(frames.insert(d.frame()).second) << "frame " << d.frame() << " twice";
    EXPECT_EQ(d.header().stamp().sec(), 1000 + d.frame());
    ExpectSameDescriptor(d, expected[d.frame() % 3], "frame " + std::to_string(d.frame()));
  }
}

}  // namespace
}  // namespace vpr::extractor_testing
