// The CDR check on hand-serialised payloads (cdr_writer.h): bounds, cuts, and the version rule of
// docs/dds.md "Versions" in both directions (a newer reader reading an older, shorter sample; an
// older reader reading a newer, longer one).
#include "dds/cdr_check.h"

#include <gtest/gtest.h>

#include "cdr_writer.h"
#include "dds/wire_layout.h"

namespace vpr::dds {
namespace {

using idl_testing::CdrWriter;
using Outcome = CdrCheck::Outcome;

CdrCheck Check(const WireStruct& layout, const std::vector<uint8_t>& b, uint32_t reader_version = 1) {
  return CheckCdr(layout, b.data(), b.size(), reader_version);
}

// A version-`v` Command as Command.idl lays it out.
CdrWriter Command(uint32_t v, const std::string& command = "save", const std::string& argument = "now") {
  CdrWriter w;
  w.U32(v).String("client-1").U64(42).String(command).String(argument);
  return w;
}

// Command as a version 2 would be: one field appended.
WireStruct CommandV2() {
  WireStruct s = CommandLayout();
  s.name = "vpr_msgs::msg::Command";
  s.fields.push_back({"priority", {WireKind::kUint32, 0, nullptr}, false, 0});
  return s;
}

TEST(CdrCheck, AcceptsAWholeSampleAndSaysWhereItsFieldsEnd) {
  const CdrWriter w = Command(1);
  const CdrCheck c = Check(CommandLayout(), w.bytes());
  EXPECT_EQ(c.outcome, Outcome::kWhole) << c.reason;
  EXPECT_EQ(c.wire_version, 1u);
  EXPECT_EQ(c.fields, 5u);
  EXPECT_EQ(c.valid_bytes + 4, w.size());
  // Big endian (representation 00 00) reads the same.
  const std::vector<uint8_t> be = {0, 0, 0, 0,                  // encapsulation: CDR, big endian
                                   0, 0, 0, 1,                  // wire_version 1
                                   0, 0, 0, 2, 'c', 0, 0, 0,    // client_id "c" (length 2), padding to 12
                                   0, 0, 0, 0,                  // padding: a uint64 is 8-aligned
                                   0, 0, 0, 0, 0, 0, 0, 7,      // sequence_number 7
                                   0, 0, 0, 1, 0, 0, 0, 0,      // command "", padding
                                   0, 0, 0, 1, 0};              // argument ""
  const CdrCheck big = Check(CommandLayout(), be);
  EXPECT_EQ(big.outcome, Outcome::kWhole) << big.reason;
  EXPECT_EQ(big.wire_version, 1u);
}

TEST(CdrCheck, ANewerReaderTakesAnOlderShorterSample) {
  // Written by version 1, read by version 2: `priority` is missing, as the rule allows.
  const CdrCheck c = Check(CommandV2(), Command(1).bytes(), 2);
  EXPECT_EQ(c.outcome, Outcome::kOlder) << c.reason;
  EXPECT_EQ(c.fields, 5u);
  // Padding a vendor appends (up to 3 bytes) does not count as a field.
  CdrWriter padded = Command(1, "save", "no");  // the argument ends 1 byte before a 4-byte boundary
  padded.Raw({0});
  EXPECT_EQ(Check(CommandV2(), padded.bytes(), 2).outcome, Outcome::kOlder);
  // The same short sample claiming the reader's own version is refused: it should have the field.
  const CdrCheck same = Check(CommandV2(), Command(2).bytes(), 2);
  EXPECT_EQ(same.outcome, Outcome::kRefused);
  EXPECT_EQ(same.reason,
            "the sample ends before field 'priority' although its wire_version 2 is not older than this reader's 2");
}

TEST(CdrCheck, AnOlderReaderReadsTheKnownPrefixOfANewerSample) {
  CdrWriter newer = Command(2);
  newer.U32(9);  // version 2's `priority`
  const CdrCheck c = Check(CommandLayout(), newer.bytes(), 1);
  EXPECT_EQ(c.outcome, Outcome::kWhole) << c.reason;
  EXPECT_EQ(c.fields, 5u);
  EXPECT_EQ(c.valid_bytes + 4, Command(2).size());
  // The same extra bytes from a writer of the reader's own version do not belong there.
  CdrWriter odd = Command(1);
  odd.U32(9);
  const CdrCheck refused = Check(CommandLayout(), odd.bytes(), 1);
  EXPECT_EQ(refused.outcome, Outcome::kRefused);
  EXPECT_EQ(refused.reason, "4 bytes after the last field of a version-1 vpr_msgs::msg::Command sample");
}

TEST(CdrCheck, RefusesACutInsideAField) {
  const CdrWriter w = Command(1, "save", "a longer argument");
  const CdrCheck c = Check(CommandLayout(), w.Cut(5));  // inside `argument`
  EXPECT_EQ(c.outcome, Outcome::kRefused);
  EXPECT_EQ(c.reason, "field 'argument': a string of 18 bytes, 13 bytes left in the sample");
  EXPECT_EQ(c.fields, 4u) << "the fields before the cut are whole";
  // Even from an older writer: an older sample ends at a field boundary.
  EXPECT_EQ(Check(CommandV2(), w.Cut(5), 2).outcome, Outcome::kRefused);
  EXPECT_EQ(Check(CommandLayout(), {0, 1, 0, 0}).reason, "the sample is empty (no wire_version)");
  EXPECT_EQ(Check(CommandLayout(), {0, 1}).outcome, Outcome::kRefused);
  EXPECT_EQ(Check(CommandLayout(), {0, 2, 0, 0, 1, 0, 0, 0}).reason,
            "unsupported CDR representation 2 (only plain CDR, 0 = big and 1 = little endian, is read)");
}

TEST(CdrCheck, RefusesStringsAndSequencesOverTheirBounds) {
  // command is string<32>: 32 bytes pass, 33 do not.
  EXPECT_EQ(Check(CommandLayout(), Command(1, std::string(32, 'c')).bytes()).outcome, Outcome::kWhole);
  const CdrCheck c = Check(CommandLayout(), Command(1, std::string(33, 'c')).bytes());
  EXPECT_EQ(c.outcome, Outcome::kRefused);
  EXPECT_EQ(c.reason, "field 'command': 33 bytes, over the bound of 32");
  EXPECT_EQ(c.fields, 3u);
  // wire_version 0..3, client_id "client-1" 4..16, padding to 24, sequence_number 24..31.
  EXPECT_EQ(c.valid_bytes, 32u);

  // A small ExtractorStatus claiming 100 million inputs: refused on the count, nothing read further.
  CdrWriter flood;
  flood.U32(1).String("x").U64(5).Count(100000000);
  const CdrCheck f = Check(ExtractorStatusLayout(), flood.bytes());
  EXPECT_EQ(f.outcome, Outcome::kRefused);
  EXPECT_EQ(f.reason, "field 'inputs': 100000000 entries, over the bound of 64");
  // Within the bound but more than the sample holds.
  CdrWriter short_seq;
  short_seq.U32(1).String("x").U64(5).Count(3);
  EXPECT_EQ(Check(ExtractorStatusLayout(), short_seq.bytes()).reason,
            "field 'inputs[0].source': the sample ends inside it");
}

TEST(CdrCheck, NamesTheNestedFieldThatBreaksABound) {
  // An Answer whose second match has 65537 bytes of metadata.
  CdrWriter w;
  w.U32(1).String("c").U64(1).U8(1).String("");      // wire_version .. error
  w.String("cam").I64(3).I32(0).U32(0).String("");   // source, frame, header
  w.U64(0).Bool(false).Bool(false);                  // reference_id, duplicate, enrolled
  w.Count(2);
  for (int m = 0; m < 2; ++m)
    w.U64(m + 1).String("ref").I64(m).I32(0).U32(0).String("f").F32(0.5f).F32(0.5f).U16(0).String(
        std::string(m == 0 ? 10 : 65537, 'x'));
  const CdrCheck c = Check(AnswerLayout(), w.bytes());
  EXPECT_EQ(c.outcome, Outcome::kRefused);
  EXPECT_EQ(c.reason, "field 'matches[1].metadata': 65537 bytes, over the bound of 65536");
  EXPECT_EQ(c.fields, 11u) << "everything before `matches` is whole";
}

TEST(CdrCheck, ScalarSequencesAreCheckedAgainstTheirBoundAndTheBytesLeft) {
  // Descriptor.words is sequence<int32, 4096>.
  auto descriptor_to_words = [](uint32_t count) {
    CdrWriter w;
    w.U32(1).String("c").U64(1).U8(0).String("cam").I64(0).I32(0).U32(0).String("").String("0a1b2c3d").U32(8).U32(2);
    w.Count(count);
    return w;
  };
  CdrWriter over = descriptor_to_words(4097);
  EXPECT_EQ(Check(DescriptorLayout(), over.bytes()).reason, "field 'words': 4097 entries, over the bound of 4096");
  CdrWriter claimed = descriptor_to_words(100);
  claimed.I32(1).I32(2);
  EXPECT_EQ(Check(DescriptorLayout(), claimed.bytes()).reason,
            "field 'words': 100 entries of 4 bytes, 8 bytes left in the sample");
}

}  // namespace
}  // namespace vpr::dds
