// Reading the enrolment journal (common/db/journal_reader.h) over hand-built files: every record in
// order with its offset; damage skipped, described and classified (torn tail, damaged tail, middle)
// with the reader resynchronising on the next valid record.
#include "db/journal_reader.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include "db/journal_test_support.h"
#include "testing/test_support.h"

namespace vpr {
namespace {

using testing::HandBytes;
using testing::HandRecord;
using testing::JournalOfAdds;
using testing::TempDir;
using testing::WriteBytes;
using Kind = JournalDamage::Kind;

// The ids of every record Next returns, with their offsets.
std::vector<std::pair<ReferenceId, uint64_t>> ReadAll(JournalReader& reader) {
  std::vector<std::pair<ReferenceId, uint64_t>> got;
  JournalRecord record;
  uint64_t offset = 0;
  while (reader.Next(&record, &offset)) got.emplace_back(record.info.id, offset);
  return got;
}

std::vector<std::pair<ReferenceId, uint64_t>> Expected(const std::vector<size_t>& ends,
                                                       const std::vector<ReferenceId>& ids) {
  std::vector<std::pair<ReferenceId, uint64_t>> out;
  for (ReferenceId id : ids) out.emplace_back(id, ends[id - 1]);
  return out;
}

TEST(JournalReader, ReadsEveryRecordWithItsOffset) {
  TempDir dir;
  std::vector<size_t> ends;
  const std::vector<uint8_t> j = JournalOfAdds(4, &ends);
  WriteBytes(dir.File("j.log"), j, j.size());
  JournalReader reader(dir.File("j.log"));
  EXPECT_EQ(reader.header_length(), ends[0]);
  EXPECT_EQ(ReadAll(reader), Expected(ends, {1, 2, 3, 4}));
  EXPECT_TRUE(reader.damages().empty());
  EXPECT_EQ(reader.records(), 4u);
  EXPECT_EQ(reader.good_length(), j.size());
}

// A flipped payload byte: the record's own length leads to the next one (exactly one record lost).
TEST(JournalReader, ResynchronisesOnTheDamagedRecordsOwnLength) {
  TempDir dir;
  std::vector<size_t> ends;
  std::vector<uint8_t> j = JournalOfAdds(4, &ends);
  j[ends[1] + 30] ^= 0x02;  // record 2
  WriteBytes(dir.File("j.log"), j, j.size());
  JournalReader reader(dir.File("j.log"));
  EXPECT_EQ(ReadAll(reader), Expected(ends, {1, 3, 4}));
  ASSERT_EQ(reader.damages().size(), 1u);
  const JournalDamage& d = reader.damages()[0];
  EXPECT_EQ(d.kind, Kind::kMiddle);
  EXPECT_EQ(d.offset, ends[1]);
  EXPECT_EQ(d.end, ends[2]);
  EXPECT_TRUE(d.one_record);
  EXPECT_EQ(d.Describe("j"), "journal 'j': damaged record at byte " + std::to_string(ends[1]) + ": " + d.reason +
                                 "; " + std::to_string(ends[2] - ends[1]) + " bytes from byte " +
                                 std::to_string(ends[1]) + " hold no valid record, the next valid record starts at byte " +
                                 std::to_string(ends[2]) + " (its own length leads there: one record lost)");
}

// A destroyed frame: the next record is found by scanning byte by byte.
TEST(JournalReader, ResynchronisesByScanningWhenTheFrameIsGone) {
  TempDir dir;
  std::vector<size_t> ends;
  std::vector<uint8_t> j = JournalOfAdds(4, &ends);
  for (size_t i = 0; i < kJournalFrameBytes; ++i) j[ends[1] + i] = 0xA5;
  WriteBytes(dir.File("j.log"), j, j.size());
  JournalReader reader(dir.File("j.log"));
  EXPECT_EQ(ReadAll(reader), Expected(ends, {1, 3, 4}));
  ASSERT_EQ(reader.damages().size(), 1u);
  EXPECT_EQ(reader.damages()[0].end, ends[2]);
  EXPECT_FALSE(reader.damages()[0].one_record);
  EXPECT_TRUE(testing::Contains(reader.damages()[0].reason, "exceeds the largest possible record"));
}

// A metadata field holding a whole framed record: with the enclosing record's length intact the
// reader jumps over it instead of taking it for a record.
TEST(JournalReader, PrefersTheDamagedRecordsLengthToARecordInsideItsPayload) {
  TempDir dir;
  std::vector<size_t> ends;
  std::vector<uint8_t> j = JournalOfAdds(1, &ends);
  ReferenceInfo info = testing::JournalInfo(2);
  const std::vector<uint8_t> inner = EncodeJournalRemove(1);
  info.metadata.assign(inner.begin(), inner.end());
  const std::vector<uint8_t> outer = EncodeJournalAdd(info, testing::JournalDescriptor(2));
  const size_t outer_at = j.size();
  j.insert(j.end(), outer.begin(), outer.end());
  const std::vector<uint8_t> last = EncodeJournalAdd(testing::JournalInfo(3), testing::JournalDescriptor(3));
  j.insert(j.end(), last.begin(), last.end());
  j[outer_at + 1] ^= 0x80;  // the outer record's checksum
  WriteBytes(dir.File("j.log"), j, j.size());
  JournalReader reader(dir.File("j.log"));
  const auto got = ReadAll(reader);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[1], std::make_pair(ReferenceId{3}, uint64_t{outer_at + outer.size()}));
}

TEST(JournalReader, TornTailsAreProvenCutShort) {
  TempDir dir;
  std::vector<size_t> ends;
  const std::vector<uint8_t> j = JournalOfAdds(2, &ends);
  for (size_t cut : {size_t{3}, kJournalFrameBytes, kJournalFrameBytes + 10}) {
    WriteBytes(dir.File("j.log"), j, j.size() - (ends[2] - ends[1]) + cut);
    JournalReader reader(dir.File("j.log"));
    EXPECT_EQ(ReadAll(reader), Expected(ends, {1}));
    ASSERT_EQ(reader.damages().size(), 1u);
    EXPECT_EQ(reader.damages()[0].kind, Kind::kTornTail) << "cut " << cut;
    EXPECT_EQ(reader.damages()[0].offset, ends[1]);
    EXPECT_EQ(reader.damages()[0].end, ends[1] + cut);
  }
}

TEST(JournalReader, BytesThatAreNoRecordAtTheEndAreADamagedTail) {
  TempDir dir;
  std::vector<size_t> ends;
  std::vector<uint8_t> j = JournalOfAdds(2, &ends);
  const std::string junk = "not a journal record at all, just text that ended up here";
  j.insert(j.end(), junk.begin(), junk.end());
  WriteBytes(dir.File("j.log"), j, j.size());
  JournalReader reader(dir.File("j.log"));
  EXPECT_EQ(ReadAll(reader), Expected(ends, {1, 2}));
  ASSERT_EQ(reader.damages().size(), 1u);
  EXPECT_EQ(reader.damages()[0].kind, Kind::kDamagedTail);
  EXPECT_EQ(reader.damages()[0].bytes(), junk.size());
  EXPECT_FALSE(reader.damages()[0].one_record);
}

TEST(JournalReader, RefusesWhatIsNotARegularFile) {
  TempDir dir;
  const std::string fifo = dir.File("fifo.log");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_VPR_ERROR(JournalReader{fifo}, "journal '" + fifo + "'", "FIFO");
  EXPECT_VPR_ERROR(JournalReader{"/dev/zero"}, "/dev/zero", "character device");
}

}  // namespace
}  // namespace vpr
