// `vpr query --montage FILE`: the picture of each query beside the reference the matcher chose. The
// inliers it draws are found here again (the reference image re-encoded, its regions verified against
// the query's); they must be the very inliers the matcher counted from the signature `vpr enrol`
// sent: two routes to one number. Needs the shared model and Gardens Point (skips without).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <regex>

#include "matcher_fixture.h"

#ifndef VPR_CLI_EXE
#error "VPR_CLI_EXE (the path of vpr) must be defined by the build"
#endif

namespace vpr::matcher_testing {
namespace {

namespace fs = std::filesystem;

class QueryMontageTest : public MatcherFixture {
 protected:
  void SetUp() override {
    if (!vpr::testing::HaveSqueezeNetAndGardensPoint()) GTEST_SKIP() << vpr::testing::NoSqueezeNetOrGardensPoint();
    MatcherFixture::SetUp();
    setenv("VPR_MODEL_SPECS", VPR_MODEL_SPEC_DIR, 1);
    const std::string gp = vpr::testing::SharedDataDir() + "/datasets/gardens_point_walking/";
    fs::create_directories(dir_.File("refs"));
    fs::create_directories(dir_.File("queries"));
    for (const char* f : {"Image000.jpg", "Image060.jpg", "Image120.jpg"})
      fs::copy_file(gp + "day_right/" + f, dir_.File("refs/") + f);
    for (const char* f : {"Image061.jpg", "Image119.jpg"}) fs::copy_file(gp + "day_left/" + f, dir_.File("queries/") + f);
    std::string out;
    ASSERT_EQ(Vpr({"vocab", "train", "--model", "squeezenet1.1_places365", "--blob", "fire6/concat", "--regions", "100",
                   "--words", "8", "--images", dir_.File("refs"), "--out", dir_.File("v.vocab")},
                  &out),
              0)
        << out;
    vocabulary_.path = dir_.File("v.vocab");
  }
  int Vpr(const std::vector<std::string>& args, std::string* output) {
    ChildProcess p(VPR_CLI_EXE, args, dir_.File("vpr_" + std::to_string(runs_++) + ".log"));
    const std::optional<int> code = p.WaitExit(kTimeout * 4);
    *output = p.Output();
    EXPECT_TRUE(code.has_value()) << "vpr " << args.front() << " did not finish: " << *output;
    return code.value_or(-1);
  }
  std::vector<std::string> With(std::vector<std::string> args) const {
    for (const char* a : {"--vocab"}) args.push_back(a);
    args.push_back(dir_.File("v.vocab"));
    for (const auto& a : {std::string("--domain"), std::to_string(domain_), std::string("--timeout-ms"),
                          std::string("15000")})
      args.push_back(a);
    return args;
  }
  int runs_ = 0;
};

TEST_F(QueryMontageTest, DrawsTheInliersTheMatcherCounted) {
  StartMatcher();
  std::string out;
  ASSERT_EQ(Vpr(With({"enrol", "--images", dir_.File("refs"), "--source", "day_right"}), &out), 0) << out;
  const std::string png = dir_.File("montage.png");
  ASSERT_EQ(Vpr(With({"query", "--images", dir_.File("queries"), "--montage", png, "--reference-images",
                      dir_.File("refs")}),
                &out),
            0)
      << out;
  // The matcher's inliers, in query order, from the best-reference lines.
  std::vector<int> matcher_inliers;
  const std::regex best(R"(best reference \d+ \(source 'day_right' frame \d+, [^)]*\) score [0-9.]+ \(cosine [0-9.]+, (\d+) inliers\))");
  for (auto it = std::sregex_iterator(out.begin(), out.end(), best); it != std::sregex_iterator(); ++it)
    matcher_inliers.push_back(std::stoi((*it)[1]));
  ASSERT_EQ(matcher_inliers.size(), 2u) << out;
  EXPECT_GT(matcher_inliers[0] + matcher_inliers[1], 0) << "nothing re-ranked: " << out;
  std::string expected = "montage: " + png + " (2 pairs";
  for (int n : matcher_inliers) expected += "; " + std::to_string(n) + " inliers drawn";
  EXPECT_TRUE(vpr::testing::Contains(out, expected + ")")) << "expected '" << expected << ")' in\n" << out;
  const cv::Mat picture = cv::imread(png, cv::IMREAD_COLOR);
  ASSERT_FALSE(picture.empty()) << png << " is not a readable image";
  // Two pairs of a query and a reference (640 x 480 each) fit in it.
  EXPECT_GE(picture.cols, 2 * 320);
  EXPECT_GE(picture.rows, 2 * 240);
}

TEST_F(QueryMontageTest, AMissingReferenceImageFailsBeforeThePictureNamingIt) {
  StartMatcher();
  std::string out;
  ASSERT_EQ(Vpr(With({"enrol", "--images", dir_.File("refs"), "--source", "day_right"}), &out), 0) << out;
  fs::create_directories(dir_.File("elsewhere"));
  const std::string png = dir_.File("none.png");
  EXPECT_EQ(Vpr(With({"query", "--images", dir_.File("queries"), "--montage", png, "--reference-images",
                      dir_.File("elsewhere")}),
                &out),
            1)
      << out;
  EXPECT_TRUE(vpr::testing::Contains(out, "--reference-images '" + dir_.File("elsewhere") + "': no image 'Image"))
      << out;
  EXPECT_FALSE(fs::exists(png));
  // Usage errors, before anything is encoded or sent.
  EXPECT_EQ(Vpr(With({"query", "--images", dir_.File("queries"), "--montage", png}), &out), 2) << out;
  EXPECT_TRUE(vpr::testing::Contains(out, "--montage needs --reference-images DIR")) << out;
  EXPECT_EQ(Vpr(With({"query", "--images", dir_.File("queries"), "--reference-images", dir_.File("refs")}), &out), 2)
      << out;
  EXPECT_TRUE(vpr::testing::Contains(out, "--reference-images and --query-images go with --montage FILE")) << out;
}

}  // namespace
}  // namespace vpr::matcher_testing
