// Reading the answers CSV of vpr-extractor --answers-csv (common/io/answers_csv.h): the documented
// header, quoted fields, empty matches, and errors naming file and line.
#include "io/answers_csv.h"

#include <gtest/gtest.h>

#include "testing/test_support.h"

namespace vpr {
namespace {

using testing::TempDir;

const char kHeader[] = "source,frame,reference_id,reference_source,reference_frame,score,known_place,error\n";

TEST(AnswersCsv, ReadsEveryField) {
  TempDir dir;
  const std::string path = dir.Write("a.csv", std::string(kHeader) + "cam0,3,17,\"map, north\",12,0.25,1,\n" +
                                                 "cam0,4,,,,,0,\"no \"\"match\"\"\"\n\n");
  const std::vector<AnswerRecord> r = ReadAnswersCsv(path);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].source, "cam0");
  EXPECT_EQ(r[0].frame, 3);
  EXPECT_TRUE(r[0].has_match);
  EXPECT_EQ(r[0].reference_id, 17u);
  EXPECT_EQ(r[0].reference_source, "map, north");
  EXPECT_EQ(r[0].reference_frame, 12);
  EXPECT_EQ(r[0].score, 0.25);
  EXPECT_FALSE(r[1].has_match);
  EXPECT_EQ(r[1].error, "no \"match\"");
  EXPECT_EQ(ParseAnswersCsv(std::string(kHeader), "mem").size(), 0u);
}

TEST(AnswersCsv, ErrorsNameFileAndLine) {
  TempDir dir;
  const std::string wrong = dir.Write("w.csv", "source,frame\ncam0,1\n");
  EXPECT_VPR_ERROR(ReadAnswersCsv(wrong), wrong + ":1: expected the header");
  const std::string empty = dir.Write("e.csv", "");
  EXPECT_VPR_ERROR(ReadAnswersCsv(empty), empty + ":1: expected the header");
  const std::string fields = dir.Write("f.csv", std::string(kHeader) + "cam0,1,2\n");
  EXPECT_VPR_ERROR(ReadAnswersCsv(fields), fields + ":2: expected 8 fields, found 3");
  const std::string number = dir.Write("n.csv", std::string(kHeader) + "cam0,x,,,,,0,\n");
  EXPECT_VPR_ERROR(ReadAnswersCsv(number), number + ":2: frame 'x' is not a number");
  EXPECT_VPR_ERROR(ReadAnswersCsv(dir.File("absent.csv")), "absent.csv", "does not exist");
}

}  // namespace
}  // namespace vpr
