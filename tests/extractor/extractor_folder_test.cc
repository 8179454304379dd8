// vpr-extractor as a separate process on folders of synthetic images: the descriptors a test
// subscriber receives over loopback DDS must be the library's offline encoding of the same files,
// with source, frame, role, vocabulary id and query parameters as asked; a corrupt file is counted
// and skipped; --answers-csv writes the answers a (fake) matcher gave.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <opencv2/videoio.hpp>
#include <set>
#include <sstream>

#include <sys/resource.h>

#include "dds/descriptor_wire.h"
#include "io/answers_csv.h"
#include "io/atomic_file.h"
#include "testing/child_process.h"
#include "testing/png_bomb.h"
#include "testing/dds_endpoints.h"
#include "testing/extractor_fixture.h"
#include "testing/synthetic_images.h"
#include "testing/test_support.h"

namespace vpr::extractor_testing {
namespace {

const Millis kRunTimeout(120000);

class ExtractorFolder : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string missing = MissingData();
    if (!missing.empty()) GTEST_SKIP() << "needs the shared model and Gardens Point frames: " << missing;
    vocab_ = &TrainedVocabulary::Get();
    refs_ = tmp_.File("refs");
    queries_ = tmp_.File("queries");
    std::filesystem::create_directories(refs_);
    std::filesystem::create_directories(queries_);
    ref_files_ = {WriteSyntheticImage(refs_ + "/a.png", 11), WriteSyntheticImage(refs_ + "/b.png", 12)};
    // Frame order is file-name order: q0, q1, q2 (corrupt), q3.
    query_files_ = {WriteSyntheticImage(queries_ + "/q0.png", 21), WriteSyntheticImage(queries_ + "/q1.jpg", 22),
                    WriteSyntheticImage(queries_ + "/q3.png", 23)};
    tmp_.Write("queries/q2.jpg", "\xff\xd8\xff\xe0 this is not really a JPEG");
  }

  std::vector<std::string> BaseArgs(int domain) const {
    return {"--vocab", vocab_->path, "--domain", std::to_string(domain), "--workers", "2", "--stats-interval-ms", "0"};
  }

  vpr::testing::TempDir tmp_;
  TrainedVocabulary* vocab_ = nullptr;
  std::string refs_, queries_;
  std::vector<std::string> ref_files_, query_files_;
};

TEST_F(ExtractorFolder, PublishesTheOfflineEncodingOfEveryReadableImage) {
  const int domain = TestDomain();
  DescriptorSink sink(domain);
  ASSERT_TRUE(sink.UsesProfileTransportsOnly());
  std::vector<std::string> args = BaseArgs(domain);
  for (std::string a : {"--images", refs_.c_str(), "--images", queries_.c_str(), "--role", "query", "--top-k", "3",
                        "--include-source", "refs", "--exclude-source", "queries", "--exclude-recent-frames", "4",
                        "--exclude-recent-seconds", "2.5", "--exit-when-done"})
    args.push_back(a);
  ChildProcess extractor(VPR_EXTRACTOR_EXE, args);
  const std::optional<int> code = extractor.WaitExit(kRunTimeout);
  ASSERT_TRUE(code.has_value()) << "extractor did not finish:\n" << extractor.Output();
  // Exit 1: query frame 2 is corrupt, so not every frame was answered.
  ASSERT_EQ(*code, 1) << extractor.Output();
  // It exits only once every descriptor was answered, so all 5 are here.
  ASSERT_TRUE(sink.BlockFor(5, Millis(10000))) << extractor.Output();
  const std::vector<vpr_msgs::msg::Descriptor> got = sink.Received();
  EXPECT_EQ(got.size(), 5u);

  std::vector<RegionSignature> ref_signatures, query_signatures;
  const std::vector<VladDescriptor> ref_expected = vocab_->EncodeFiles(ref_files_, &ref_signatures);
  const std::vector<VladDescriptor> query_expected = vocab_->EncodeFiles(query_files_, &query_signatures);
  const std::map<int64_t, size_t> query_index = {{0, 0}, {1, 1}, {3, 2}};  // frame -> file (frame 2 is corrupt)
  const std::vector<std::string> query_names = {"q0.png", "q1.jpg", "q3.png"};
  std::set<std::pair<std::string, int64_t>> seen;
  std::set<uint64_t> sequence_numbers;
  for (const vpr_msgs::msg::Descriptor& d : got) {
    const std::string what = d.source() + " frame " + std::to_string(d.frame());
    EXPECT_TRUE(seen.insert({d.source(), d.frame()}).second) << "duplicate " << what;
    EXPECT_TRUE(sequence_numbers.insert(d.sequence_number()).second) << "duplicate sequence number";
    EXPECT_EQ(d.client_id(), got.front().client_id());
    EXPECT_EQ(d.client_id().rfind("vpr-extractor-", 0), 0u) << d.client_id();
    EXPECT_EQ(d.vocabulary_id(), vocab_->vocabulary.id());
    EXPECT_EQ(d.wire_version(), 1u);
    if (d.source() == "refs") {
      ASSERT_TRUE(d.frame() == 0 || d.frame() == 1) << what;
      EXPECT_EQ(d.kind(), vpr_msgs::msg::KIND_ENROL);
      EXPECT_EQ(d.metadata(), d.frame() == 0 ? "{\"file\":\"a.png\"}" : "{\"file\":\"b.png\"}");
      EXPECT_EQ(d.header().frame_id(), d.frame() == 0 ? "a.png" : "b.png");
      EXPECT_EQ(sink.TopicOf(d.sequence_number()), dds::Topics().enrolments);
      EXPECT_EQ(d.top_k(), 0u);  // query parameters are for queries only
      EXPECT_TRUE(d.include_sources().empty());
      EXPECT_EQ(d.exclude_recent_frames(), 0);
      ExpectSameDescriptor(d, ref_expected[d.frame()], what);
      EXPECT_GT(d.regions().count(), 0) << what << ": every descriptor carries its region signature";
      EXPECT_TRUE(dds::FromWire(d.regions()) == ref_signatures[d.frame()]) << what;
    } else {
      ASSERT_EQ(d.source(), "queries");
      ASSERT_TRUE(query_index.count(d.frame())) << what;
      EXPECT_EQ(d.kind(), vpr_msgs::msg::KIND_QUERY);
      EXPECT_EQ(d.metadata(), "{\"file\":\"" + query_names[query_index.at(d.frame())] + "\"}");
      EXPECT_EQ(d.header().frame_id(), query_names[query_index.at(d.frame())]);
      EXPECT_EQ(sink.TopicOf(d.sequence_number()), dds::Topics().queries);
      EXPECT_EQ(d.top_k(), 3u);
      EXPECT_EQ(d.include_sources(), std::vector<std::string>{"refs"});
      EXPECT_EQ(d.exclude_sources(), std::vector<std::string>{"queries"});
      EXPECT_EQ(d.exclude_recent_frames(), 4);
      EXPECT_EQ(d.exclude_recent_ns(), 2500000000);
      ExpectSameDescriptor(d, query_expected[query_index.at(d.frame())], what);
      EXPECT_GT(d.regions().count(), 0) << what;
      EXPECT_TRUE(dds::FromWire(d.regions()) == query_signatures[query_index.at(d.frame())]) << what;
    }
  }
  EXPECT_EQ(sequence_numbers, (std::set<uint64_t>{1, 2, 3, 4, 5}));

  const std::string out = extractor.Output();
  EXPECT_NE(out.find("source queries frame 2: skipped: image file '" + queries_ + "/q2.jpg': JPEG header unreadable"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("refs (folder, reference): received 2, encoded 2, published 2, dropped 0, lost 0, failed 0"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("queries (folder, query): received 4, encoded 3, published 3, dropped 0, lost 0, failed 1"),
            std::string::npos)
      << out;
  // The fake matcher stored both references and answered the 3 readable queries; frame 2 is listed.
  EXPECT_NE(out.find("refs enrolments: stored 2 (duplicates already stored 0), rejected 0, unconfirmed 0, failed 0"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("queries queries: answered 3, rejected 0, unconfirmed 0, failed 1"), std::string::npos) << out;
  EXPECT_NE(out.find("not stored or answered: 1 of 6 frames:\n    queries frame 2 (q2.jpg): failed"), std::string::npos)
      << out;
}

// Peak resident memory of the largest child this process has reaped, in bytes.
uint64_t PeakRssOfChildren() {
  rusage u{};
  ::getrusage(RUSAGE_CHILDREN, &u);
  return static_cast<uint64_t>(u.ru_maxrss) * 1024;
}

// Truncated and corrupt JPEGs (which libjpeg decodes with a warning) and a 30000 x 30000 PNG bomb
// (1.5 MB that would take 2.7 GB per worker as BGR) in a real run: each a failed frame, named in the
// log, while the good images are published as usual and the extractor stays small.
TEST_F(ExtractorFolder, DamagedJpegsAndAPixelBombAreFailedFramesWithinBoundedMemory) {
  const std::string dir = tmp_.File("hostile");
  std::filesystem::create_directories(dir);
  std::vector<uint8_t> jpeg;
  ASSERT_TRUE(cv::imencode(".jpg", SyntheticImage(31), jpeg, {cv::IMWRITE_JPEG_QUALITY, 90}));
  const std::vector<uint8_t> truncated(jpeg.begin(), jpeg.begin() + static_cast<long>(jpeg.size() * 6 / 10));
  // Two bytes of the entropy-coded data overwritten with a marker (a flat synthetic image can take
  // random bytes without libjpeg noticing: JPEG has no checksum, so only what the decoder sees counts).
  std::vector<uint8_t> corrupt = jpeg;
  corrupt[corrupt.size() / 2] = 0xFF;
  corrupt[corrupt.size() / 2 + 1] = 0xD9;
  ASSERT_FALSE(cv::imdecode(truncated, cv::IMREAD_COLOR).empty()) << "OpenCV alone refuses it: the test proves nothing";
  ASSERT_FALSE(cv::imdecode(corrupt, cv::IMREAD_COLOR).empty()) << "OpenCV alone refuses it: the test proves nothing";
  // Frames in file-name order: 0 good, 1 truncated, 2 corrupt, 3 bomb, 4 good.
  const std::vector<std::string> good = {WriteSyntheticImage(dir + "/0_good.png", 41), WriteSyntheticImage(dir + "/4_good.jpg", 42)};
  vpr::WriteFileAtomically(dir + "/1_truncated.jpg", truncated);
  vpr::WriteFileAtomically(dir + "/2_corrupt.jpg", corrupt);
  vpr::WriteFileAtomically(dir + "/3_bomb.png", vpr::testing::PngBomb(30000, 30000));

  const int domain = TestDomain();
  DescriptorSink sink(domain);
  std::vector<std::string> args = BaseArgs(domain);
  for (std::string a : {"--images", dir.c_str(), "--source", "hostile", "--exit-when-done"}) args.push_back(a);
  ChildProcess extractor(VPR_EXTRACTOR_EXE, args);
  const std::optional<int> code = extractor.WaitExit(kRunTimeout);
  ASSERT_TRUE(code.has_value()) << "extractor did not finish:\n" << extractor.Output();
  const uint64_t peak = PeakRssOfChildren();
  // Exit 1: three frames were not stored (each listed).
  ASSERT_EQ(*code, 1) << extractor.Output();
  const std::string out = extractor.Output();
  EXPECT_NE(out.find("hostile (folder, reference): received 5, encoded 2, published 2, dropped 0, lost 0, failed 3"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("frame 1: skipped: image file '" + dir + "/1_truncated.jpg': damaged JPEG (Premature end of JPEG file)"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("frame 2: skipped: image file '" + dir + "/2_corrupt.jpg': damaged JPEG (Corrupt JPEG data"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("frame 3: skipped: image file '" + dir + "/3_bomb.png': PNG of 30000x30000 = 900000000 pixels "
                     "exceeds the limit of 50000000 (--max-pixels); not decoded"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("not stored or answered: 3 of 5 frames:\n    hostile frame 1 (1_truncated.jpg): failed\n"
                     "    hostile frame 2 (2_corrupt.jpg): failed\n    hostile frame 3 (3_bomb.png): failed"),
            std::string::npos)
      << out;
  ASSERT_TRUE(sink.BlockFor(2, Millis(10000))) << out;
  const std::vector<VladDescriptor> expected = vocab_->EncodeFiles(good);
  for (const vpr_msgs::msg::Descriptor& d : sink.Received()) {
    ASSERT_TRUE(d.frame() == 0 || d.frame() == 4) << "frame " << d.frame() << " was published";
    ExpectSameDescriptor(d, expected[d.frame() == 0 ? 0 : 1], "frame " + std::to_string(d.frame()));
  }
  // The bomb alone would have taken 2.7 GB in a worker; the whole extractor stays far below it.
  std::printf("vpr-extractor peak resident memory: %.0f MB\n", static_cast<double>(peak) / (1 << 20));
  EXPECT_LT(peak, uint64_t{1} << 30);
}

// A fake matcher: enrolments are acknowledged; query frame f gets reference 1000+f of source "refs",
// frame 10*f (stamp 100+f s, frame_id "r<10f>.png"), score 0.5 + f/10, cosine 0.25, 40+f inliers,
// known_place for even f, decided on "cosine", threshold 0.125, margin 0.0625, re-ranked; frame 3
// gets an error.
vpr_msgs::msg::Answer FakeAnswer(const vpr_msgs::msg::Descriptor& d) {
  vpr_msgs::msg::Answer a;
  a.client_id(d.client_id());
  a.sequence_number(d.sequence_number());
  if (d.kind() == vpr_msgs::msg::KIND_ENROL) {
    a.kind(vpr_msgs::msg::ANSWER_ENROLLED);
    a.reference_id(7);
  } else if (d.frame() == 3) {
    a.kind(vpr_msgs::msg::ANSWER_ERROR);
    a.error("database busy, try again");
  } else {
    a.kind(vpr_msgs::msg::ANSWER_MATCHES);
    vpr_msgs::msg::Match best, second;
    best.reference_id(1000 + d.frame());
    best.source("refs");
    best.frame(10 * d.frame());
    best.header().stamp().sec(static_cast<int32_t>(100 + d.frame()));
    best.header().frame_id("r" + std::to_string(10 * d.frame()) + ".png");
    best.score(0.5f + d.frame() / 10.f);
    best.cosine(0.25f);
    best.inliers(static_cast<uint16_t>(40 + d.frame()));
    second.reference_id(1);
    second.source("other");
    second.score(0.01f);
    second.cosine(0.01f);
    a.matches({best, second});
    a.known_place(d.frame() % 2 == 0);
    a.decided_on("cosine");
    a.decision_value(best.score());
    a.threshold(0.125f);
    a.margin(0.0625f);
    a.reranked(true);
  }
  return a;
}

TEST_F(ExtractorFolder, AnswersCsvHoldsEveryMatchOfEveryQuery) {
  const int domain = TestDomain();
  DescriptorSink matcher(domain, FakeAnswer);
  const std::string csv = tmp_.File("answers.csv");
  std::vector<std::string> args = BaseArgs(domain);
  for (std::string a : {"--images", refs_.c_str(), "--images", queries_.c_str(), "--role", "query", "--source", "qs",
                        "--answers-csv", csv.c_str(), "--exit-when-done"})
    args.push_back(a);
  ChildProcess extractor(VPR_EXTRACTOR_EXE, args);
  const std::optional<int> code = extractor.WaitExit(kRunTimeout);
  ASSERT_TRUE(code.has_value()) << extractor.Output();
  // Exit 1: query frame 3 was refused by the matcher (ANSWER_ERROR), so not every query was answered.
  ASSERT_EQ(*code, 1) << extractor.Output();
  EXPECT_NE(extractor.Output().find("  rejected 1: database busy, try again"), std::string::npos) << extractor.Output();
  std::ifstream in(csv);
  std::stringstream text;
  text << in.rdbuf();
  // Sorted by frame, one line per match; the corrupt frame 2 was never sent, so it has no line. The
  // query's frame_id is its file name, its stamp 0 (unknown for folders); the error line leaves the
  // match and decision columns empty.
  EXPECT_EQ(text.str(),
            AnswersCsvHeader() + "\n" +
                "qs,0,0,q0.png,1,1000,refs,0,100000000000,r0.png,0.5,0.25,40,1,cosine,0.5,0.125,0.0625,1,,0,,,,,,,\n"  // %.9g: floats round-trip
                "qs,0,0,q0.png,2,1,other,0,0,,0.00999999978,0.00999999978,0,1,cosine,0.5,0.125,0.0625,1,,0,,,,,,,\n"
                "qs,1,0,q1.jpg,1,1001,refs,10,101000000000,r10.png,0.600000024,0.25,41,0,cosine,0.600000024,0.125,0.0625,1,,0,,,,,,,\n"
                "qs,1,0,q1.jpg,2,1,other,0,0,,0.00999999978,0.00999999978,0,0,cosine,0.600000024,0.125,0.0625,1,,0,,,,,,,\n"
                "qs,3,0,q3.png,,,,,,,,,,,,,,,,,,,,,,,,\"database busy, try again\"\n")
      << extractor.Output();
  // Read back as `vpr eval --answers` does: one record per query, its matches in rank order.
  const std::vector<AnswerRecord> back = ReadAnswersCsv(csv);
  ASSERT_EQ(back.size(), 3u);
  EXPECT_EQ(back[0].frame_id, "q0.png");
  ASSERT_EQ(back[0].matches.size(), 2u);
  EXPECT_EQ(back[0].matches[0].reference_id, 1000u);
  EXPECT_EQ(back[0].matches[0].stamp_ns, 100000000000);
  EXPECT_EQ(back[0].matches[1].source, "other");
  EXPECT_EQ(static_cast<float>(back[1].matches[0].score), 0.6f) << "%.9g gives the float back exactly";
  EXPECT_TRUE(back[0].answered && back[0].known_place && !back[1].known_place);
  EXPECT_FALSE(back[2].answered);
  EXPECT_TRUE(back[2].matches.empty());
  EXPECT_EQ(back[2].error, "database busy, try again");
}

TEST_F(ExtractorFolder, FailsClearlyWhenNoMatcherAppears) {
  std::vector<std::string> args = BaseArgs(TestDomain());
  for (std::string a : {"--images", refs_.c_str(), "--wait-matcher-ms", "300", "--exit-when-done"}) args.push_back(a);
  ChildProcess extractor(VPR_EXTRACTOR_EXE, args);
  const std::optional<int> code = extractor.WaitExit(kRunTimeout);
  ASSERT_TRUE(code.has_value()) << extractor.Output();
  EXPECT_EQ(*code, 1);
  EXPECT_NE(extractor.Output().find("no matcher answered within 300 ms"), std::string::npos)
      << extractor.Output();
}

TEST_F(ExtractorFolder, SigintWhileWaitingForAMatcherExitsCleanlyWithASummary) {
  std::vector<std::string> args = BaseArgs(TestDomain());
  for (std::string a : {"--images", refs_.c_str(), "--wait-matcher-ms", "600000", "--exit-when-done"})
    args.push_back(a);
  ChildProcess extractor(VPR_EXTRACTOR_EXE, args);
  ASSERT_TRUE(extractor.WaitForOutput("waiting up to 600000 ms for a matcher", kRunTimeout)) << extractor.Output();
  EXPECT_EQ(extractor.Interrupt(Millis(20000)), 0) << extractor.Output();
  EXPECT_NE(extractor.Output().find("refs (folder, reference): received 0, encoded 0, published 0"), std::string::npos)
      << extractor.Output();
}

TEST_F(ExtractorFolder, VideoFileGivesEveryFrameWithItsIndexAndPosition) {
  const std::string video = tmp_.File("clip.avi");
  {
    cv::VideoWriter writer(video, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10, cv::Size(320, 240));
    if (!writer.isOpened()) GTEST_SKIP() << "OpenCV cannot write MJPG video here";
    for (uint64_t seed : {31, 32, 33}) writer.write(SyntheticImage(seed));
  }
  // Offline: the frames as OpenCV decodes them, encoded by the library.
  std::vector<VladDescriptor> expected;
  cv::VideoCapture capture(video);
  ASSERT_TRUE(capture.isOpened());
  for (cv::Mat frame; capture.read(frame);) expected.push_back(vocab_->Encode(frame));
  ASSERT_EQ(expected.size(), 3u);

  const int domain = TestDomain();
  DescriptorSink sink(domain);
  std::vector<std::string> args = BaseArgs(domain);
  for (std::string a : {"--video", video.c_str(), "--exit-when-done"}) args.push_back(a);
  ChildProcess extractor(VPR_EXTRACTOR_EXE, args);
  const std::optional<int> code = extractor.WaitExit(kRunTimeout);
  ASSERT_TRUE(code.has_value()) << extractor.Output();
  ASSERT_EQ(*code, 0) << extractor.Output();
  ASSERT_TRUE(sink.BlockFor(3, Millis(10000))) << extractor.Output();
  std::vector<vpr_msgs::msg::Descriptor> got = sink.Received();
  ASSERT_EQ(got.size(), 3u);
  std::sort(got.begin(), got.end(), [](const auto& a, const auto& b) { return a.frame() < b.frame(); });
  for (int64_t f = 0; f < 3; ++f) {
    const vpr_msgs::msg::Descriptor& d = got[f];
    EXPECT_EQ(d.source(), "clip");  // the file's stem
    EXPECT_EQ(d.frame(), f);
    EXPECT_EQ(d.kind(), vpr_msgs::msg::KIND_ENROL);
    // 10 frames/s: frame f starts at f * 100 ms of the video.
    EXPECT_EQ(d.header().stamp().sec(), 0);
    EXPECT_EQ(d.header().stamp().nanosec(), static_cast<uint32_t>(f * 100000000));
    ExpectSameDescriptor(d, expected[f], "video frame " + std::to_string(f));
  }
  EXPECT_NE(extractor.Output().find("clip (video, reference): received 3, encoded 3, published 3"), std::string::npos)
      << extractor.Output();
}

TEST(ExtractorCommandLine, BadUsageExitsWithTwoNamingTheFlag) {
  ChildProcess missing_vocab(VPR_EXTRACTOR_EXE, {"--images", "/nonexistent"});
  EXPECT_EQ(missing_vocab.WaitExit(Millis(30000)), std::optional<int>(2));
  EXPECT_EQ(missing_vocab.Output(), "vpr-extractor: error: missing required flag --vocab\nrun with --help for usage\n");
  ChildProcess typo(VPR_EXTRACTOR_EXE, {"--vocab", "v", "--images", "d", "--worker", "2"});
  EXPECT_EQ(typo.WaitExit(Millis(30000)), std::optional<int>(2));
  EXPECT_NE(typo.Output().find("unknown option --worker (did you mean --workers?)"), std::string::npos)
      << typo.Output();
}

}  // namespace
}  // namespace vpr::extractor_testing

namespace vpr::extractor_testing {
namespace {

// Four workers, and frame 0 four times larger than the rest (its forward pass the slowest by far):
// the workers finish frames 1..3 first, yet the matcher receives the input's frames in frame order
// (the matcher's per-source sequence restarts on a frame that comes after a later one), and the
// corrupt frame 4 holds up none after it.
TEST_F(ExtractorFolder, FourWorkersSendEachInputsFramesInFrameOrder) {
  const std::string dir = tmp_.File("ordered");
  std::filesystem::create_directories(dir);
  cv::imwrite(dir + "/f00.png", SyntheticImage(50, 1280, 960));
  for (int i = 1; i < 12; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "/f%02d.png", i);
    if (i == 4) {
      tmp_.Write("ordered/f04.png", "not a PNG at all");
    } else {
      WriteSyntheticImage(dir + name, 50 + i);
    }
  }
  const int domain = TestDomain();
  DescriptorSink sink(domain);
  std::vector<std::string> args = {"--vocab", vocab_->path, "--domain", std::to_string(domain), "--workers", "4",
                                   "--stats-interval-ms", "0", "--images", dir, "--source", "ordered", "--role",
                                   "query", "--exit-when-done"};
  ChildProcess extractor(VPR_EXTRACTOR_EXE, args);
  const std::optional<int> code = extractor.WaitExit(kRunTimeout);
  ASSERT_TRUE(code.has_value()) << "extractor did not finish:\n" << extractor.Output();
  EXPECT_EQ(*code, 1) << "frame 4 is unreadable: " << extractor.Output();
  ASSERT_TRUE(sink.BlockFor(11, Millis(10000))) << extractor.Output();
  std::vector<int64_t> frames;
  std::vector<uint64_t> sequence_numbers;
  for (const vpr_msgs::msg::Descriptor& d : sink.Received()) {
    frames.push_back(d.frame());
    sequence_numbers.push_back(d.sequence_number());
  }
  EXPECT_EQ(frames, (std::vector<int64_t>{0, 1, 2, 3, 5, 6, 7, 8, 9, 10, 11})) << extractor.Output();
  EXPECT_EQ(sequence_numbers, (std::vector<uint64_t>{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11}));
  EXPECT_NE(extractor.Output().find("ordered queries: answered 11, rejected 0, unconfirmed 0, failed 1"),
            std::string::npos)
      << extractor.Output();
}

}  // namespace
}  // namespace vpr::extractor_testing
