// vpr-extractor fed as ROS 2 drivers publish (issue 11, section 2), over loopback DDS:
// - one transport per camera: an image_transport camera publishes every capture on image_raw and
//   image_raw/compressed; the extractor reads only the one --transport names, so each capture is
//   encoded once;
// - any topic (--dds-topic, a leading slash or none) of either type, the source id from the topic;
// - --max-rate keyframing: 40 frames at 5 Hz best effort, header stamps 0.2 s apart; with --max-rate 1
//   the kept frames are those at least 0.95 s of stamp after the last kept one (0, 5, 10, ... 35), the
//   others counted as skipped, never decoded.
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <map>
#include <set>
#include <thread>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "io/image_folder.h"
#include "testing/child_process.h"
#include "testing/dds_endpoints.h"
#include "testing/extractor_fixture.h"

namespace vpr::extractor_testing {
namespace {

const Millis kTimeout(60000);

std_msgs::msg::Header Header(int64_t stamp_ns) {
  std_msgs::msg::Header h;
  h.stamp().sec(static_cast<int32_t>(stamp_ns / 1000000000));
  h.stamp().nanosec(static_cast<uint32_t>(stamp_ns % 1000000000));
  h.frame_id("zed_left_optical");
  return h;
}

sensor_msgs::msg::Image RawImage(const cv::Mat& bgr, int64_t stamp_ns) {
  sensor_msgs::msg::Image m;
  m.header(Header(stamp_ns));
  m.width(bgr.cols);
  m.height(bgr.rows);
  m.encoding("bgr8");
  m.step(bgr.cols * 3);
  std::vector<uint8_t> data(static_cast<size_t>(m.step()) * bgr.rows);
  for (int r = 0; r < bgr.rows; ++r) std::memcpy(data.data() + r * m.step(), bgr.ptr(r), bgr.cols * 3);
  m.data(std::move(data));
  return m;
}

sensor_msgs::msg::CompressedImage PngImage(const cv::Mat& bgr, int64_t stamp_ns) {
  sensor_msgs::msg::CompressedImage m;
  m.header(Header(stamp_ns));
  m.format("png");
  std::vector<uint8_t> png;
  cv::imencode(".png", bgr, png);  // lossless: the extractor decodes the very pixels of `bgr`
  m.data(std::move(png));
  return m;
}

class ExtractorDdsTopic : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string missing = MissingData();
    if (!missing.empty()) GTEST_SKIP() << "needs the shared model and Gardens Point frames: " << missing;
    vocab_ = &TrainedVocabulary::Get();
    const std::vector<std::string> frames = ListImages(GardensPoint("day_left"));
    for (int i = 0; i < 5; ++i) {
      cv::Mat small;
      cv::resize(cv::imread(frames[static_cast<size_t>(20 + 35 * i)], cv::IMREAD_COLOR), small, cv::Size(320, 180), 0,
                 0, cv::INTER_AREA);
      images_.push_back(small);
      expected_.push_back(vocab_->Encode(small));
    }
  }
  // Image `i` of five distinct places (in turn), and its offline descriptor.
  const cv::Mat& ImageOf(int i) const { return images_[static_cast<size_t>(i) % images_.size()]; }
  const VladDescriptor& ExpectedOf(int64_t i) const { return expected_[static_cast<size_t>(i) % expected_.size()]; }

  TrainedVocabulary* vocab_ = nullptr;
  std::vector<cv::Mat> images_;
  std::vector<VladDescriptor> expected_;
};

// image_transport publishes each capture twice (raw and compressed); the default transport reads the
// raw one only: 6 captures, 6 descriptors, each the raw image's, frames 0..5.
TEST_F(ExtractorDdsTopic, AnImageTransportCameraIsEncodedOncePerCapture) {
  const int domain = TestDomain();
  DescriptorSink sink(domain);
  CameraPublisher camera(domain, "front");
  ChildProcess extractor(VPR_EXTRACTOR_EXE, {"--vocab", vocab_->path, "--dds-camera", "/front", "--role",
                                             "reference", "--domain", std::to_string(domain), "--workers", "2", "--stats-interval-ms", "0"});
  ASSERT_TRUE(camera.WaitDiscovery(kTimeout, 1, 0)) << extractor.Output();
  ASSERT_TRUE(sink.WaitDiscovery(kTimeout)) << extractor.Output();
  ASSERT_TRUE(extractor.WaitForOutput("matched a publisher on rt/front/image_raw ", kTimeout)) << extractor.Output();
  constexpr int kCaptures = 6;
  for (int i = 0; i < kCaptures; ++i) {
    const int64_t stamp = 1700000000000000000 + i * 200000000LL;
    auto raw = RawImage(ImageOf(i), stamp);
    auto png = PngImage(ImageOf(i + 1), stamp);  // another image: a descriptor of it would show
    ASSERT_TRUE(camera.Publish(raw));
    ASSERT_TRUE(camera.Publish(png));
    ASSERT_TRUE(sink.BlockFor(static_cast<size_t>(i) + 1, kTimeout)) << extractor.Output();
  }
  EXPECT_EQ(extractor.Interrupt(), 0) << extractor.Output();
  const std::string out = extractor.Output();
  EXPECT_EQ(out.find("rt/front/image_raw/compressed"), std::string::npos) << "subscribed to the compressed topic\n"
                                                                          << out;
  EXPECT_NE(out.find("front (dds camera, reference): received 6, encoded 6, published 6, dropped 0, lost 0, failed 0, "
                     "skipped 0"),
            std::string::npos)
      << out;
  const std::vector<vpr_msgs::msg::Descriptor> got = sink.Received();
  ASSERT_EQ(got.size(), static_cast<size_t>(kCaptures));
  std::set<int64_t> frames;
  for (const auto& d : got) {
    EXPECT_EQ(d.source(), "front") << "the default source id is the camera without its slash";
    EXPECT_TRUE(frames.insert(d.frame()).second) << "frame " << d.frame() << " twice";
    EXPECT_EQ(d.header().stamp().nanosec(), static_cast<uint32_t>((d.frame() * 200000000LL) % 1000000000));
    ExpectSameDescriptor(d, ExpectedOf(d.frame()), "frame " + std::to_string(d.frame()));
  }
  EXPECT_EQ(*frames.rbegin(), kCaptures - 1);
}

// Any topic name, both transports, --max-rate per input: 40 captures at 5 Hz, best effort, on a raw
// topic and its compressed twin. Raw at 1 Hz keeps frames 0, 5, ..., 35 (8); compressed at 0.5 Hz
// keeps 0, 10, 20, 30 (4: 1.8 s < 0.95 x 2 s <= 2.0 s).
TEST_F(ExtractorDdsTopic, AnyTopicEitherTransportKeepsFramesAtMostAtTheMaxRate) {
  const int domain = TestDomain();
  DescriptorSink sink(domain);
  CameraPublisher camera(domain, "rt/zed/left/image_rect_color", "rt/zed/left/image_rect_color/compressed",
                         /*reliable=*/false);
  ChildProcess extractor(VPR_EXTRACTOR_EXE, {"--vocab",
                                             vocab_->path,
                                             "--dds-topic",
                                             "/zed/left/image_rect_color",
                                             "--max-rate",
                                             "1",
                                             "--role",
                                             "query",
                                             "--dds-topic",
                                             "zed/left/image_rect_color/compressed",
                                             "--transport",
                                             "compressed",
                                             "--max-rate",
                                             "0.5",
                                             "--source",
                                             "zed_png",
                                             "--role",
                                             "query",
                                             "--domain",
                                             std::to_string(domain),
                                             "--workers",
                                             "2",
                                             "--stats-interval-ms",
                                             "0"});
  ASSERT_TRUE(camera.WaitDiscovery(kTimeout)) << extractor.Output();
  ASSERT_TRUE(sink.WaitDiscovery(kTimeout)) << extractor.Output();
  ASSERT_TRUE(extractor.WaitForOutput("matched a publisher on rt/zed/left/image_rect_color ", kTimeout))
      << extractor.Output();
  ASSERT_TRUE(extractor.WaitForOutput("matched a publisher on rt/zed/left/image_rect_color/compressed ", kTimeout))
      << extractor.Output();
  constexpr int kCaptures = 40;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < kCaptures; ++i) {
    const int64_t stamp = 1700000000000000000 + i * 200000000LL;  // 5 Hz by the header
    auto raw = RawImage(ImageOf(i / 5), stamp);                   // a new place every second: kept frames differ
    auto png = PngImage(ImageOf(i / 5), stamp);
    ASSERT_TRUE(camera.Publish(raw));
    ASSERT_TRUE(camera.Publish(png));
    std::this_thread::sleep_until(start + Millis(200 * (i + 1)));  // and by the clock
  }
  ASSERT_TRUE(sink.BlockFor(12, kTimeout)) << extractor.Output();
  EXPECT_EQ(extractor.Interrupt(), 0) << extractor.Output();
  const std::string out = extractor.Output();
  const std::vector<uint64_t> raw_counts = SummaryCounts(out, "zed/left/image_rect_color (dds topic, query)");
  const std::vector<uint64_t> png_counts = SummaryCounts(out, "zed_png (dds topic, query)");
  ASSERT_EQ(raw_counts.size(), 6u) << out;
  ASSERT_EQ(png_counts.size(), 6u) << out;
  // Best effort over loopback: a lost sample would change which frames are kept; none is expected.
  ASSERT_EQ(raw_counts[0], 40u) << out;
  ASSERT_EQ(png_counts[0], 40u) << out;
  EXPECT_NE(out.find("zed/left/image_rect_color (dds topic, query): received 40, encoded 8, published 8, dropped 0, "
                     "lost 0, failed 0, skipped 32"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("zed_png (dds topic, query): received 40, encoded 4, published 4, dropped 0, lost 0, failed 0, "
                     "skipped 36"),
            std::string::npos)
      << out;

  std::map<std::string, std::set<int64_t>> frames;
  for (const auto& d : sink.Received()) {
    EXPECT_TRUE(frames[d.source()].insert(d.frame()).second) << d.source() << " frame " << d.frame() << " twice";
    EXPECT_EQ(d.header().frame_id(), "zed_left_optical");
    ExpectSameDescriptor(d, ExpectedOf(d.frame() / 5), d.source() + " frame " + std::to_string(d.frame()));
  }
  EXPECT_EQ(frames["zed/left/image_rect_color"], (std::set<int64_t>{0, 5, 10, 15, 20, 25, 30, 35}));
  EXPECT_EQ(frames["zed_png"], (std::set<int64_t>{0, 10, 20, 30}));
  EXPECT_EQ(frames.size(), 2u);
}

}  // namespace
}  // namespace vpr::extractor_testing
