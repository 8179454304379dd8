// The answers CSV: a hand-written file read field by field, records written and read back
// unchanged, and every malformed line refused naming the file, line and field.
#include "io/answers_csv.h"

#include <gtest/gtest.h>

#include "testing/test_support.h"

namespace vpr {
namespace {

// decision_value .. error of an answered query, no sequence (after score, cosine, inliers, known_place, decided_on)
const std::string kRow2 = ",0.5,0.1,0,0,,0,,,,,,,\n";

TEST(AnswersCsv, ReadsAHandWrittenFile) {
  vpr::testing::TempDir dir;
  const std::string path = dir.Write(
      "a.csv", AnswersCsvHeader() + "\n" +
                   "day,0,1500000000000000001,left.jpg,1,17,night,2,99,n2.jpg,0.412345,0.4,3,1,cosine,0.412345,0.1,0.25,1,1,0,,,,,,,\n"
                   "day,0,1500000000000000001,left.jpg,2,18,night,3,100,\"n,3.jpg\",0.3,0.3,0,1,cosine,0.412345,0.1,0.25,1,1,0,,,,,,,\n"
                   "day,1,0,,,,,,,,,,,0,cosine,0,0.1,0,0,,1,44,night,7,0.75,0.125,5,\n"
                   "day,2,0,x.jpg,,,,,,,,,,,,,,,,,,,,,,,,\"busy, \"\"retry\"\"\"\n");
  const std::vector<AnswerRecord> r = ReadAnswersCsv(path);
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[0].source, "day");
  EXPECT_EQ(r[0].frame, 0);
  EXPECT_EQ(r[0].stamp_ns, 1500000000000000001);
  EXPECT_EQ(r[0].frame_id, "left.jpg");
  ASSERT_EQ(r[0].matches.size(), 2u);
  EXPECT_EQ(r[0].matches[0].reference_id, 17u);
  EXPECT_EQ(r[0].matches[0].source, "night");
  EXPECT_EQ(r[0].matches[0].frame, 2);
  EXPECT_EQ(r[0].matches[0].stamp_ns, 99);
  EXPECT_EQ(r[0].matches[0].frame_id, "n2.jpg");
  EXPECT_EQ(r[0].matches[0].score, 0.412345);
  EXPECT_EQ(r[0].matches[0].cosine, 0.4);
  EXPECT_EQ(r[0].matches[0].inliers, 3u);
  EXPECT_EQ(r[0].threshold, 0.1);
  EXPECT_TRUE(r[0].reranked);
  EXPECT_TRUE(r[0].map_request);  // its enrolled column is 1
  EXPECT_TRUE(r[0].enrolled);
  EXPECT_EQ(r[0].matches[1].inliers, 0u);
  EXPECT_EQ(r[0].matches[1].frame_id, "n,3.jpg");
  EXPECT_TRUE(r[0].answered);
  EXPECT_TRUE(r[0].known_place);
  EXPECT_EQ(r[0].decided_on, "cosine");
  EXPECT_EQ(r[0].decision_value, 0.412345);
  EXPECT_EQ(r[0].margin, 0.25);
  EXPECT_FALSE(r[0].sequence_valid);
  // Answered with no match, but a sequence result.
  EXPECT_TRUE(r[1].matches.empty());
  EXPECT_TRUE(r[1].answered);
  EXPECT_FALSE(r[1].known_place);
  EXPECT_TRUE(r[1].sequence_valid);
  EXPECT_FALSE(r[1].map_request);  // a query: the enrolled column is empty
  EXPECT_EQ(r[1].sequence_reference_id, 44u);
  EXPECT_EQ(r[1].sequence_reference_source, "night");
  EXPECT_EQ(r[1].sequence_reference_frame, 7);
  EXPECT_EQ(r[1].sequence_score, 0.75);
  EXPECT_EQ(r[1].sequence_margin, 0.125);
  EXPECT_EQ(r[1].sequence_length, 5u);
  // Not answered: the error, quoted with a comma and doubled quotes.
  EXPECT_FALSE(r[2].answered);
  EXPECT_EQ(r[2].frame_id, "x.jpg");
  EXPECT_EQ(r[2].error, "busy, \"retry\"");
}

TEST(AnswersCsv, WritesWhatItReads) {
  vpr::testing::TempDir dir;
  std::vector<AnswerRecord> records(3);
  records[0].source = "robot,1";
  records[0].frame = -4;
  records[0].stamp_ns = -1;
  records[0].frame_id = "cam \"front\"";
  records[0].answered = true;
  records[0].known_place = true;
  records[0].decided_on = "reranked";
  records[0].decision_value = 0.1f;
  records[0].margin = 0.05f;
  records[0].threshold = 0.0852f;
  records[0].reranked = true;
  records[0].map_request = true;  // a map request the matcher did not enrol (a known place)
  for (int i = 0; i < 3; ++i)
    records[0].matches.push_back({static_cast<uint64_t>(100 + i), "map", 10 + i, 1000 + i, "f" + std::to_string(i),
                                  static_cast<double>(0.3f - 0.1f * i), static_cast<double>(0.2f - 0.1f * i),
                                  static_cast<uint32_t>(7 * i)});
  records[1].source = "robot,1";
  records[1].frame = 5;
  records[1].answered = true;
  records[1].sequence_valid = true;
  records[1].map_request = true;
  records[1].enrolled = true;
  records[1].sequence_reference_id = 7;
  records[1].sequence_reference_source = "map";
  records[1].sequence_reference_frame = 3;
  records[1].sequence_score = 0.5;
  records[1].sequence_margin = 0.25;
  records[1].sequence_length = 4;
  records[2].source = "robot,1";
  records[2].frame = 6;
  records[2].error = "no answer";
  const std::string path = dir.File("b.csv");
  WriteAnswersCsv(path, records);
  const std::vector<AnswerRecord> back = ReadAnswersCsv(path);
  ASSERT_EQ(back.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(back[i].source, records[i].source);
    EXPECT_EQ(back[i].frame, records[i].frame);
    EXPECT_EQ(back[i].stamp_ns, records[i].stamp_ns);
    EXPECT_EQ(back[i].frame_id, records[i].frame_id);
    EXPECT_EQ(back[i].answered, records[i].answered);
    EXPECT_EQ(back[i].known_place, records[i].known_place);
    EXPECT_EQ(back[i].decided_on, records[i].decided_on);
    EXPECT_EQ(static_cast<float>(back[i].decision_value), static_cast<float>(records[i].decision_value));
    EXPECT_EQ(static_cast<float>(back[i].threshold), static_cast<float>(records[i].threshold));
    EXPECT_EQ(back[i].reranked, records[i].reranked);
    EXPECT_EQ(back[i].map_request, records[i].map_request);
    EXPECT_EQ(back[i].enrolled, records[i].enrolled);
    EXPECT_EQ(back[i].sequence_valid, records[i].sequence_valid);
    EXPECT_EQ(back[i].sequence_reference_id, records[i].sequence_reference_id);
    EXPECT_EQ(back[i].sequence_length, records[i].sequence_length);
    EXPECT_EQ(back[i].error, records[i].error);
    ASSERT_EQ(back[i].matches.size(), records[i].matches.size());
    for (size_t m = 0; m < back[i].matches.size(); ++m) {
      EXPECT_EQ(back[i].matches[m].reference_id, records[i].matches[m].reference_id);
      EXPECT_EQ(back[i].matches[m].frame_id, records[i].matches[m].frame_id);
      EXPECT_EQ(back[i].matches[m].stamp_ns, records[i].matches[m].stamp_ns);
      EXPECT_EQ(static_cast<float>(back[i].matches[m].score), static_cast<float>(records[i].matches[m].score));
      EXPECT_EQ(static_cast<float>(back[i].matches[m].cosine), static_cast<float>(records[i].matches[m].cosine));
      EXPECT_EQ(back[i].matches[m].inliers, records[i].matches[m].inliers);
    }
  }
}

TEST(AnswersCsv, RefusesMalformedFilesNamingTheLine) {
  vpr::testing::TempDir dir;
  const std::string head = AnswersCsvHeader() + "\n";
  const std::string good = "q,0,0,,1,5,r,0,0,,0.5,0.5,0,1,cosine" + kRow2;
  auto refused = [&](const std::string& name, const std::string& text) {
    const std::string path = dir.Write(name, text);
    try {
      ReadAnswersCsv(path);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_VPR_ERROR(ReadAnswersCsv(dir.File("none.csv")), "does not exist");
  EXPECT_EQ(refused("empty.csv", ""), dir.File("empty.csv") + ": empty (expected the header '" + AnswersCsvHeader() + "')");
  EXPECT_NE(refused("old.csv", "source,frame,reference_id,reference_source,reference_frame,score,known_place,error\n")
                .find(":1: this is the older answers format (8 columns"),
            std::string::npos);
  EXPECT_NE(refused("v1.csv", "source,frame,stamp_ns,frame_id,rank,reference_id,reference_source,reference_frame,"
                               "reference_stamp_ns,reference_frame_id,score,known_place,decided_on,decision_value,"
                               "margin,sequence_valid,sequence_reference_id,sequence_reference_source,"
                               "sequence_reference_frame,sequence_score,sequence_margin,sequence_length,error\n")
                .find(":1: this answers file has no cosine and inliers columns"),
            std::string::npos);
  EXPECT_NE(refused("decisions.csv",
                    "source,frame,stamp_ns,frame_id,rank,reference_id,reference_source,reference_frame,"
                    "reference_stamp_ns,reference_frame_id,score,cosine,inliers,known_place,decided_on,decision_value,"
                    "threshold,margin,reranked,sequence_valid,sequence_reference_id,sequence_reference_source,"
                    "sequence_reference_frame,sequence_score,sequence_margin,sequence_length,error\n")
                .find(":1: this answers file has no enrolled column (written before --role map)"),
            std::string::npos);
  EXPECT_NE(refused("header.csv", "source,frame\n").find(":1: expected the header"), std::string::npos);
  EXPECT_EQ(refused("short.csv", head + "q,0,0\n"), dir.File("short.csv") + ":2: expected 28 fields, found 3");
  EXPECT_EQ(refused("frame.csv", head + "q,zero,0,,1,5,r,0,0,,0.5,0.5,0,1,cosine" + kRow2),
            dir.File("frame.csv") + ":2: frame 'zero' is not a number");
  EXPECT_EQ(refused("id.csv", head + "q,0,0,,1,-5,r,0,0,,0.5,0.5,0,1,cosine" + kRow2),
            dir.File("id.csv") + ":2: reference id '-5' is not a number");
  EXPECT_EQ(refused("score.csv", head + "q,0,0,,1,5,r,0,0,,0.5x,0.5,0,1,cosine" + kRow2),
            dir.File("score.csv") + ":2: score '0.5x' is not a number");
  EXPECT_EQ(refused("flag.csv", head + "q,0,0,,1,5,r,0,0,,0.5,0.5,0,yes,cosine" + kRow2),
            dir.File("flag.csv") + ":2: known_place 'yes' is not 0 or 1");
  EXPECT_EQ(refused("rank0.csv", head + "q,0,0,,0,5,r,0,0,,0.5,0.5,0,1,cosine" + kRow2),
            dir.File("rank0.csv") + ":2: rank 0 (ranks count from 1)");
  // A rank 2 must follow the rank 1 of the same query.
  EXPECT_EQ(refused("gap.csv", head + good + "q,0,0,,3,6,r,0,0,,0.4,0.5,0,1,cosine" + kRow2),
            dir.File("gap.csv") + ":3: match of rank 3 of query 'q' frame 0 does not follow its rank 2");
  EXPECT_EQ(refused("other.csv", head + good + "q,1,0,,2,6,r,0,0,,0.4,0.5,0,1,cosine" + kRow2),
            dir.File("other.csv") + ":3: match of rank 2 of query 'q' frame 1 does not follow its rank 1");
  EXPECT_EQ(refused("ok.csv", head + good), "(accepted)");
  // The same rules on text in memory (the fuzz target's entry), naming the given path.
  EXPECT_EQ(ParseAnswersCsv(head + good, "mem").size(), 1u);
  EXPECT_VPR_ERROR(ParseAnswersCsv("", "mem"), "mem: empty (expected the header");
  EXPECT_VPR_ERROR(ParseAnswersCsv(head + "q,0,0\n", "mem"), "mem:2: expected 28 fields, found 3");
}

}  // namespace
}  // namespace vpr
