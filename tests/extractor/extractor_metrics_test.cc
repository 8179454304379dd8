// vpr-extractor --metrics-port and vpr-matcher --metrics-port together: the real executables over
// loopback DDS, an extractor enrolling a folder of 3 readable images and 1 corrupt file into a
// durable matcher. Each endpoint is scraped once every frame's fate is known, and its values are
// checked against independent routes: the folder's files, the library's offline encoding of the same
// images (descriptor words and signature bytes), the journal file's size on disk, and the
// extractor's own summary.
#include <gtest/gtest.h>

#include <filesystem>
#include <thread>

#include "testing/child_process.h"
#include "testing/extractor_fixture.h"
#include "testing/metrics_scrape.h"
#include "testing/synthetic_images.h"
#include "testing/test_support.h"

#ifndef VPR_MATCHER_EXE
#error "VPR_MATCHER_EXE (the path of vpr-matcher) must be defined by the build"
#endif

namespace vpr::extractor_testing {
namespace {

using vpr::testing::FreePort;
using vpr::testing::Scraped;
using Millis = std::chrono::milliseconds;

class ExtractorMetricsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string missing = MissingData();
    if (!missing.empty()) GTEST_SKIP() << "needs the shared model and Gardens Point frames: " << missing;
    vocab_ = &TrainedVocabulary::Get();
    refs_ = tmp_.File("refs");
    std::filesystem::create_directories(refs_);
    // Frame order is file-name order: a0, a1, a2 (corrupt), a3.
    files_ = {WriteSyntheticImage(refs_ + "/a0.png", 31), WriteSyntheticImage(refs_ + "/a1.png", 32),
              WriteSyntheticImage(refs_ + "/a3.png", 33)};
    tmp_.Write("refs/a2.jpg", "\xff\xd8\xff\xe0 not a JPEG");
  }

  vpr::testing::TempDir tmp_;
  TrainedVocabulary* vocab_ = nullptr;
  std::string refs_;
  std::vector<std::string> files_;
};

TEST_F(ExtractorMetricsTest, BothEndpointsCountTheFramesOfAFolder) {
  const int domain = TestDomain();
  const int matcher_port = FreePort();
  int extractor_port = FreePort();
  while (extractor_port == matcher_port) extractor_port = FreePort();
  const std::string database = tmp_.File("refs.vprdb");
  ChildProcess matcher(VPR_MATCHER_EXE,
                       {"--vocab", vocab_->path, "--domain", std::to_string(domain), "--id", "metrics-matcher",
                        "--database", database, "--metrics-port", std::to_string(matcher_port)},
                       tmp_.File("matcher.log"));
  ASSERT_TRUE(matcher.WaitForOutput("ready", Millis(30000))) << matcher.Output();
  // No --exit-when-done: it keeps serving its metrics after the folder is done, until SIGTERM.
  ChildProcess extractor(VPR_EXTRACTOR_EXE,
                         {"--vocab", vocab_->path, "--domain", std::to_string(domain), "--workers", "1",
                          "--stats-interval-ms", "0", "--images", refs_, "--metrics-port",
                          std::to_string(extractor_port)},
                         tmp_.File("extractor.log"));

  // Every frame's fate known: the outcome counters add up to the folder's 4 files, and every file has
  // left the pipeline (a worker counts its frame published just after handing it over).
  const std::string in = "role=reference,source=refs";
  const Scraped e = vpr::testing::ScrapeWhen(
      extractor_port,
      [](const Scraped& now) {
        return now.Sum("vpr_extractor_frame_outcomes_total") >= 4 &&
               now.Sum("vpr_extractor_frames_total", {"stage=published"}) +
                       now.Sum("vpr_extractor_frames_total", {"stage=failed"}) >=
                   4;
      },
      Millis(90000));
  ASSERT_TRUE(e.ok()) << e.text() << "\nextractor log:\n" << extractor.Output();
  // The matcher counts an answer just after writing it: wait for the 3 the extractor got.
  const Scraped m = vpr::testing::ScrapeWhen(matcher_port, [](const Scraped& now) {
    return now.Sum("vpr_matcher_answers_total", {"outcome=enrolled"}) >= 3;
  });
  ASSERT_TRUE(m.ok()) << m.text() << "\nmatcher log:\n" << matcher.Output();

  // The extractor: 4 files read, the corrupt one failed, 3 encoded, handed over, stored.
  EXPECT_EQ(e.at("vpr_extractor_frames_total{" + in + ",stage=received}"), 4);
  EXPECT_EQ(e.at("vpr_extractor_frames_total{" + in + ",stage=failed}"), 1);
  EXPECT_EQ(e.at("vpr_extractor_frames_total{" + in + ",stage=encoded}"), 3);
  EXPECT_EQ(e.at("vpr_extractor_frames_total{" + in + ",stage=published}"), 3);
  EXPECT_EQ(e.at("vpr_extractor_frames_total{" + in + ",stage=dropped}"), 0);
  EXPECT_EQ(e.at("vpr_extractor_frame_outcomes_total{outcome=stored," + in + "}"), 3);
  EXPECT_EQ(e.at("vpr_extractor_frame_outcomes_total{outcome=failed," + in + "}"), 1);
  EXPECT_EQ(e.at("vpr_extractor_frame_outcomes_total{outcome=duplicate," + in + "}"), 0);
  EXPECT_EQ(e.at("vpr_extractor_frame_outcomes_total{outcome=rejected," + in + "}"), 0);
  EXPECT_EQ(e.at("vpr_extractor_frame_outcomes_total{outcome=unconfirmed," + in + "}"), 0);
  EXPECT_EQ(e.at("vpr_extractor_requests_sent_total{}"), 3 + e.at("vpr_extractor_resends_total{}"));
  EXPECT_EQ(e.at("vpr_extractor_in_flight{}"), 0);
  EXPECT_EQ(e.at("vpr_extractor_in_flight_limit{}"), 128);  // --max-in-flight's default
  EXPECT_EQ(e.at("vpr_extractor_queue_capacity{}"), 16);   // --queue's default
  EXPECT_EQ(e.at("vpr_extractor_encode_seconds_count{" + in + "}"), 3);
  EXPECT_GT(e.at("vpr_extractor_encode_seconds_sum{" + in + "}"), 0);
  EXPECT_EQ(e.at("vpr_extractor_answer_seconds_count{" + in + "}"), 3);
  EXPECT_EQ(e.at("vpr_extractor_answer_seconds_bucket{le=+Inf," + in + "}"), 3);

  // The matcher: what the library's offline encoding of the 3 images says it must hold.
  std::vector<RegionSignature> signatures;
  const std::vector<VladDescriptor> expected = vocab_->EncodeFiles(files_, &signatures);
  double words = 0, signature_bytes = 0;
  for (size_t i = 0; i < expected.size(); ++i) {
    words += static_cast<double>(expected[i].words.size());
    signature_bytes += static_cast<double>(signatures[i].boxes.size() + signatures[i].codes.size());
  }
  ASSERT_GT(signature_bytes, 0);
  const std::string id = "matcher=metrics-matcher";
  EXPECT_EQ(m.at("vpr_matcher_database_references{" + id + "}"), 3);
  EXPECT_EQ(m.at("vpr_matcher_references_added_total{" + id + "}"), 3);
  EXPECT_EQ(m.at("vpr_matcher_answers_total{" + id + ",outcome=enrolled}"), 3);
  EXPECT_EQ(m.at("vpr_matcher_database_bytes{" + id + ",part=values}"), words * vocab_->vocabulary.K() * 4);
  EXPECT_EQ(m.at("vpr_matcher_database_bytes{" + id + ",part=signatures}"), signature_bytes);
  EXPECT_EQ(m.at("vpr_matcher_journal_records{" + id + "}"), 3);
  EXPECT_EQ(m.at("vpr_matcher_journal_bytes{" + id + "}"), std::filesystem::file_size(database + ".journal"));

  // The extractor's own summary says the same, once it is stopped.
  extractor.Terminate();
  const std::string out = extractor.Output();
  EXPECT_NE(out.find("refs (folder, reference): received 4, encoded 3, published 3, dropped 0, lost 0, failed 1"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("refs enrolments: stored 3 (duplicates already stored 0), rejected 0, unconfirmed 0, failed 1"),
            std::string::npos)
      << out;
  EXPECT_EQ(matcher.Terminate(), 0) << matcher.Output();
}

}  // namespace
}  // namespace vpr::extractor_testing
