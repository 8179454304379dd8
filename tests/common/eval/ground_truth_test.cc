// Ground truth (common/eval/ground_truth.h): the frame-tolerance rule and the ground-truth file.
#include "eval/ground_truth.h"

#include <gtest/gtest.h>

#include "testing/test_support.h"

namespace vpr {
namespace {

using testing::TempDir;

TEST(GroundTruth, FromToleranceClipsToReferences) {
  // 5 queries, 4 references, |r - q| <= 1: q0 {0,1}, q1 {0,1,2}, q2 {1,2,3}, q3 {2,3}, q4 {3} (4, 5 do not exist).
  const GroundTruth gt = GroundTruth::FromTolerance(5, 4, 1);
  EXPECT_EQ(gt.queries(), 5);
  EXPECT_EQ(gt.Correct(0), (std::vector<int>{0, 1}));
  EXPECT_EQ(gt.Correct(1), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(gt.Correct(2), (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(gt.Correct(3), (std::vector<int>{2, 3}));
  EXPECT_EQ(gt.Correct(4), (std::vector<int>{3}));
  EXPECT_TRUE(gt.IsCorrect(2, 3));
  EXPECT_FALSE(gt.IsCorrect(2, 0));
  EXPECT_TRUE(gt.HasAnyCorrect(4));
  EXPECT_EQ(gt.description(), "frame index +-1");
}

TEST(GroundTruth, FromToleranceZeroAndBeyondReferences) {
  const GroundTruth gt = GroundTruth::FromTolerance(3, 2, 0);
  EXPECT_EQ(gt.Correct(0), (std::vector<int>{0}));
  EXPECT_EQ(gt.Correct(1), (std::vector<int>{1}));
  EXPECT_FALSE(gt.HasAnyCorrect(2));  // no reference 2
  EXPECT_VPR_ERROR(GroundTruth::FromTolerance(3, 3, -1), "tolerance", "-1");
}

TEST(GroundTruth, FromFile) {
  TempDir dir;
  const std::string path = dir.Write("gt.txt",
                                     "# query refs\n"
                                     "0 2 1\n"
                                     "2, 3 ,1  # trailing comment\n"
                                     "\n"
                                     "1 0\n"
                                     "0 2\n");  // repeated query: merged, duplicate 2 dropped
  const GroundTruth gt = GroundTruth::FromFile(path, 4, 5);
  EXPECT_EQ(gt.queries(), 4);
  EXPECT_EQ(gt.Correct(0), (std::vector<int>{1, 2}));
  EXPECT_EQ(gt.Correct(1), (std::vector<int>{0}));
  EXPECT_EQ(gt.Correct(2), (std::vector<int>{1, 3}));
  EXPECT_FALSE(gt.HasAnyCorrect(3));
  EXPECT_TRUE(testing::Contains(gt.description(), path));
}

TEST(GroundTruth, FromFileErrorsNameFileAndLine) {
  TempDir dir;
  const std::string bad_query = dir.Write("q.txt", "0 1\n4 0\n");
  EXPECT_VPR_ERROR(GroundTruth::FromFile(bad_query, 4, 5), bad_query + ":2:", "query index 4");
  const std::string neg_query = dir.Write("n.txt", "-1 0\n");
  EXPECT_VPR_ERROR(GroundTruth::FromFile(neg_query, 4, 5), neg_query + ":1:", "query index -1");
  const std::string bad_ref = dir.Write("r.txt", "# c\n\n1 0 5\n");
  EXPECT_VPR_ERROR(GroundTruth::FromFile(bad_ref, 4, 5), bad_ref + ":3:", "reference index 5");
  const std::string word = dir.Write("w.txt", "0 1\n1 x\n");
  EXPECT_VPR_ERROR(GroundTruth::FromFile(word, 4, 5), word + ":2:", "'x' is not an integer");
  const std::string frac = dir.Write("f.txt", "1 2.5\n");
  EXPECT_VPR_ERROR(GroundTruth::FromFile(frac, 4, 5), frac + ":1:", "'2.5'");
  const std::string suffix = dir.Write("s.txt", "1 2a\n");
  EXPECT_VPR_ERROR(GroundTruth::FromFile(suffix, 4, 5), suffix + ":1:", "'2a'");
  const std::string huge = dir.Write("h.txt", "1 99999999999999999999999\n");
  EXPECT_VPR_ERROR(GroundTruth::FromFile(huge, 4, 5), huge + ":1:");
  const std::string missing = dir.File("absent.txt");
  EXPECT_VPR_ERROR(GroundTruth::FromFile(missing, 4, 5), missing, "does not exist");
}

TEST(GroundTruth, FromFileRejectsAFolder) {
  // A folder opens as an empty stream: without a check it reads as "no query has a correct reference".
  TempDir dir;
  EXPECT_VPR_ERROR(GroundTruth::FromFile(dir.path(), 4, 5), dir.path());
}

}  // namespace
}  // namespace vpr
