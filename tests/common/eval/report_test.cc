// Evaluation output files (common/eval/report.h).
#include "eval/report.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <fstream>
#include <sstream>

#include "testing/test_support.h"

namespace vpr {
namespace {

using vpr::testing::ReadTextFile;

TEST(Report, MatchesCsv) {
  EvaluationResult r;
  QueryResult a;
  a.top = {2, 0};
  a.top_scores = {0.5, 0.25};
  a.best_correct = true;
  a.first_correct_rank = 0;
  QueryResult b;
  b.top = {1};
  b.top_scores = {0.125};
  r.queries = {a, b};
  testing::TempDir dir;
  const std::string path = dir.File("matches.csv");
  WriteMatchesCsv(path, r, {"q0.jpg", "q1.jpg"}, {"r0.jpg", "r1.jpg", "r2.jpg"});
  EXPECT_EQ(ReadTextFile(path),
            "query,query_image,best_reference,reference_image,score,correct,first_correct_rank,top_k\n"
            "0,q0.jpg,2,r2.jpg,0.5,1,0,2 0\n"
            "1,q1.jpg,1,r1.jpg,0.125,0,-1,1\n");
}

TEST(Report, PrCurveCsvAndPng) {
  const std::vector<PrPoint> curve = {{1e300, 1.0, 0.0}, {0.75, 0.5, 0.5}, {0.25, 0.5, 1.0}};
  testing::TempDir dir;
  WritePrCurveCsv(dir.File("pr.csv"), curve);
  EXPECT_EQ(ReadTextFile(dir.File("pr.csv")), "threshold,precision,recall\n1e+300,1,0\n0.75,0.5,0.5\n0.25,0.5,1\n");
  WritePrCurvePng(dir.File("pr.png"), curve, "AUC 0.625");
  const cv::Mat png = cv::imread(dir.File("pr.png"));
  EXPECT_EQ(png.cols, 640);
  EXPECT_EQ(png.rows, 480);
  EXPECT_VPR_ERROR(WritePrCurveCsv(dir.File("no/such/dir/pr.csv"), curve), "no/such/dir/pr.csv");
  EXPECT_VPR_ERROR(WritePrCurvePng(dir.File("no/such/dir/pr.png"), curve, "t"), "no/such/dir/pr.png");
}

}  // namespace
}  // namespace vpr
