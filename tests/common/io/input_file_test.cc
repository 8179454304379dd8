// Opening files without trusting them (common/io/input_file.h): what is not a regular file is
// refused at once (a FIFO would block, a device never end), and every reader of the project checks
// its header before reading a file whole (a 1 GiB file of the wrong kind costs no memory).
#include "io/input_file.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstring>
#include <functional>
#include <utility>

#include "cnn/model_spec.h"
#include "db/database_file.h"
#include "db/journal_reader.h"
#include "eval/ground_truth.h"
#include "io/answers_csv.h"
#include "io/descriptor_file.h"
#include "io/vocabulary_file.h"
#include "testing/test_support.h"

namespace vpr {
namespace {

using testing::TempDir;

TEST(InputFile, ReadsARegularFile) {
  TempDir dir;
  const std::string path = dir.Write("f.bin", "0123456789");
  const InputFile f(path, "test file 'f'");
  EXPECT_EQ(f.size(), 10u);
  char two[2];
  f.ReadAt(4, two, 2);
  EXPECT_EQ(std::string(two, 2), "45");
  EXPECT_EQ(f.ReadPrefix(3), (std::vector<uint8_t>{'0', '1', '2'}));
  EXPECT_EQ(f.ReadPrefix(100).size(), 10u);
  EXPECT_EQ(f.ReadAll().size(), 10u);
  EXPECT_VPR_ERROR(f.ReadAll(9), "test file 'f'", "10 bytes, more than the 9 bytes");
  EXPECT_VPR_ERROR(f.ReadAt(8, two, 3), "test file 'f'", "ended at byte 10");
  EXPECT_VPR_ERROR(InputFile(dir.File("absent"), "test file 'absent'"), "test file 'absent'", "does not exist");
}

TEST(InputFile, RefusesWhatIsNotARegularFile) {
  TempDir dir;
  const std::string fifo = dir.File("fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // Opening a FIFO for reading blocks until a writer appears: refused without waiting.
  EXPECT_VPR_ERROR(InputFile(fifo, "x"), "x: is a FIFO (named pipe), not a regular file");
  EXPECT_VPR_ERROR(InputFile("/dev/zero", "x"), "x: is a character device");
  EXPECT_VPR_ERROR(InputFile(dir.path(), "x"), "x: is a folder");
  const std::string socket_path = dir.File("sock");
  const int s = ::socket(AF_UNIX, SOCK_STREAM, 0);
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  std::strncpy(address.sun_path, socket_path.c_str(), sizeof address.sun_path - 1);
  ASSERT_EQ(::bind(s, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
  EXPECT_VPR_ERROR(InputFile(socket_path, "x"), "x: ", "not a regular file");  // open(2) itself refuses a socket
  ::close(s);

  EXPECT_VPR_ERROR(CheckRegularFileOrAbsent(fifo, "--database"), "--database '" + fifo + "' is a FIFO");
  EXPECT_VPR_ERROR(CheckRegularFileOrAbsent("/dev/null", "--database"), "is a character device");
  CheckRegularFileOrAbsent(dir.File("absent"), "--database");
  CheckRegularFileOrAbsent(dir.Write("regular", "x"), "--database");
}

// Every reader goes through InputFile: a FIFO or a device given as any file is refused, naming it.
TEST(InputFile, EveryReaderRefusesAFifoAndADevice) {
  TempDir dir;
  const std::string fifo = dir.File("fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::vector<std::pair<const char*, std::function<void(const std::string&)>>> readers = {
      {"vocabulary", [](const std::string& p) { ReadVocabulary(p); }},
      {"descriptor file", [](const std::string& p) { ReadDescriptorSet(p); }},
      {"reference database snapshot", [](const std::string& p) { ReadDatabase(p, "", 1); }},
      {"snapshot header", [](const std::string& p) { ReadSnapshotHeader(p); }},
      {"journal", [](const std::string& p) { JournalReader{p}; }},
      {"model spec", [](const std::string& p) { ReadModelSpec(p); }},
      {"ground truth file", [](const std::string& p) { GroundTruth::FromFile(p, 1, 1); }},
      {"answers file", [](const std::string& p) { ReadAnswersCsv(p); }},
  };
  for (const auto& [name, read] : readers) {
    SCOPED_TRACE(name);
    EXPECT_VPR_ERROR(read(fifo), fifo, "FIFO");
    EXPECT_VPR_ERROR(read("/dev/zero"), "/dev/zero", "character device");
  }
}

// Peak resident memory of this process, in bytes.
uint64_t PeakRss() {
  rusage u{};
  ::getrusage(RUSAGE_SELF, &u);
  return static_cast<uint64_t>(u.ru_maxrss) * 1024;
}

// A file of 1 GiB and a page (sparse: no disk used) whose first bytes say what it is not.
std::string HugeFile(const TempDir& dir, const std::string& name, const std::string& start) {
  const std::string path = dir.Write(name, start);
  EXPECT_EQ(::truncate(path.c_str(), (off_t{1} << 30) + 4096), 0);
  return path;
}

TEST(InputFile, ReadersCheckTheHeaderBeforeReadingAHugeFile) {
  TempDir dir;
  const uint64_t before = PeakRss();
  // Another kind of file.
  const std::string text = HugeFile(dir, "text", "hello, this is not a vpr file\n");
  EXPECT_VPR_ERROR(ReadVocabulary(text), "bad magic");
  EXPECT_VPR_ERROR(ReadDescriptorSet(text), "bad magic");
  EXPECT_VPR_ERROR(ReadDatabase(text, "", 1), "bad magic");
  EXPECT_VPR_ERROR(JournalReader{text}, "bad magic");
  EXPECT_VPR_ERROR(ReadModelSpec(text), "more than the 1048576 bytes");
  EXPECT_VPR_ERROR(ReadAnswersCsv(text), "expected the header");
  EXPECT_VPR_ERROR(GroundTruth::FromFile(HugeFile(dir, "gt", "0 0\n") + "", 1, 1), "more than the");
  // The right magic and a header whose shape does not account for the size.
  std::string vocab_header = "VPRVOCAB";
  for (uint32_t v : {1u, 1u, 1u, 10u}) vocab_header.append(reinterpret_cast<const char*>(&v), 4);  // version V K N
  const float q = 1.f;
  vocab_header.append(reinterpret_cast<const char*>(&q), 4);
  vocab_header.append(8, '\0');  // two empty strings
  EXPECT_VPR_ERROR(ReadVocabulary(HugeFile(dir, "v.vocab", vocab_header)), "bytes after the checksum");
  std::string snapshot_header = "VPRREFDB";
  const uint32_t version = 1;
  const uint64_t declared = 100;
  snapshot_header.append(reinterpret_cast<const char*>(&version), 4);
  snapshot_header.append(reinterpret_cast<const char*>(&declared), 8);
  EXPECT_VPR_ERROR(ReadDatabase(HugeFile(dir, "s.vdb", snapshot_header), "", 1), "but its header declares 100");
  std::string descriptor_header = "VPRDESCS";
  descriptor_header.append(reinterpret_cast<const char*>(&version), 4);
  for (uint32_t v : {0u, 0u, 4u, 4u, 0xFFFFFFFFu}) descriptor_header.append(reinterpret_cast<const char*>(&v), 4);
  EXPECT_VPR_ERROR(ReadDescriptorSet(HugeFile(dir, "d.vdesc", descriptor_header)), "count 4294967295 exceeds");
  // Reading any one of them whole would have taken 1 GiB.
  EXPECT_LT(PeakRss() - before, uint64_t{64} << 20);
}

}  // namespace
}  // namespace vpr
