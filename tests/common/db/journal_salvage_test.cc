// What replaying a damaged journal does to its files (common/db/journal_salvage.h): the damaged
// journal kept byte for byte under a free name, cut bytes copied, the rewrite keeping every byte
// outside the damage.
#include "db/journal_salvage.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>

#include "db/journal_test_support.h"
#include "testing/test_support.h"

namespace vpr {
namespace {

using testing::FileBytes;
using testing::TempDir;
using testing::WriteBytes;

std::vector<uint8_t> Bytes(size_t n) {
  std::vector<uint8_t> b(n);
  for (size_t i = 0; i < n; ++i) b[i] = static_cast<uint8_t>(i * 7 + 1);
  return b;
}

TEST(JournalSalvage, DamagedJournalIsKeptUnderAFreeName) {
  TempDir dir;
  const std::string path = dir.File("j.log");
  const std::vector<uint8_t> bytes = Bytes(1000);
  WriteBytes(path, bytes, bytes.size());
  const std::string first = KeepDamagedJournal(path);
  const std::string second = KeepDamagedJournal(path);
  EXPECT_EQ(first.rfind(path + ".damaged-", 0), 0u) << first;
  EXPECT_NE(first, second);
  EXPECT_EQ(FileBytes(first), bytes);
  EXPECT_EQ(FileBytes(second), bytes);
  // A second name for the journal's bytes: replacing the journal (a rename over it) leaves them.
  struct stat a, b;
  ASSERT_EQ(::stat(path.c_str(), &a), 0);
  ASSERT_EQ(::stat(first.c_str(), &b), 0);
  EXPECT_EQ(a.st_ino, b.st_ino);
  WriteBytes(dir.File("new"), Bytes(3), 3);
  std::filesystem::rename(dir.File("new"), path);
  EXPECT_EQ(FileBytes(first), bytes);
}

TEST(JournalSalvage, CutBytesAreCopied) {
  TempDir dir;
  const std::string path = dir.File("j.log");
  const std::vector<uint8_t> bytes = Bytes(100);
  WriteBytes(path, bytes, bytes.size());
  const std::string copy = KeepCutBytes(path, 60);
  EXPECT_EQ(copy, path + ".cut-at-60");
  EXPECT_EQ(FileBytes(copy), std::vector<uint8_t>(bytes.begin() + 60, bytes.end()));
  EXPECT_EQ(KeepCutBytes(path, 60), path + ".cut-at-60-2");
  EXPECT_EQ(FileBytes(path), bytes);
}

TEST(JournalSalvage, RewriteKeepsEveryByteOutsideTheDamage) {
  TempDir dir;
  const std::string path = dir.File("j.log");
  const std::vector<uint8_t> bytes = Bytes(300);
  WriteBytes(path, bytes, bytes.size());
  JournalDamage a, b;
  a.offset = 50;
  a.end = 80;
  b.offset = 200;
  b.end = 300;
  RewriteJournalWithout(path, 20, {a, b});
  std::vector<uint8_t> kept(bytes.begin(), bytes.begin() + 50);
  kept.insert(kept.end(), bytes.begin() + 80, bytes.begin() + 200);
  EXPECT_EQ(FileBytes(path), kept);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  // Damage out of order or inside the header is refused, the file left as it is.
  JournalDamage header;
  header.offset = 10;
  header.end = 30;
  EXPECT_VPR_ERROR(RewriteJournalWithout(path, 20, {header}), "not in file order");
  EXPECT_VPR_ERROR(RewriteJournalWithout(path, 20, {b, a}), "not in file order");
  EXPECT_EQ(FileBytes(path), kept);
}

}  // namespace
}  // namespace vpr
