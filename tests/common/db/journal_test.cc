// The enrolment journal's bytes and its group-commit writer (common/db/journal_format.h,
// common/db/journal.h): records built by hand from docs/formats.md, appends read back, concurrent
// appenders, and a writer that cannot write.
#include "db/journal.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <filesystem>
#include <map>
#include <thread>

#include "db/journal_reader.h"
#include "db/journal_replay.h"
#include "db/journal_test_support.h"
#include "testing/test_support.h"

namespace vpr {
namespace {

using testing::FileBytes;
using testing::HandAddPayload;
using testing::HandBytes;
using testing::HandHeader;
using testing::HandRecord;
using testing::SeededDescriptor;
using testing::SeededInfo;
using testing::TempDir;

constexpr int kV = 16, kK = 8;
const JournalHeader kHeader{"vocab-j1", kV, kK, 1};

ReferenceInfo InfoWithId(uint64_t seed, ReferenceId id) {
  ReferenceInfo info = SeededInfo(seed);
  info.id = id;
  return info;
}

TEST(JournalFormat, HeaderAndRecordsAreTheDocumentedBytes) {
  EXPECT_EQ(EncodeJournalHeader(JournalHeader{"abc", 300, 7, 42}), HandHeader("abc", 300, 7, 42));

  const ReferenceInfo info = InfoWithId(5, 77);
  const VladDescriptor d = SeededDescriptor(5, kV, kK, 3);
  EXPECT_EQ(EncodeJournalAdd(info, d), HandRecord(1, HandAddPayload(info, d)));

  HandBytes id;
  id.U64(0x0102030405060708ull);
  EXPECT_EQ(EncodeJournalRemove(0x0102030405060708ull), HandRecord(2, id.b));
  HandBytes source;
  source.Str("robot-7");
  EXPECT_EQ(EncodeJournalRemoveSource("robot-7"), HandRecord(3, source.b));
  // The framing of a REMOVE by hand: 8-byte payload, type 2, crc over length+type+payload.
  const std::vector<uint8_t> r = EncodeJournalRemove(9);
  ASSERT_EQ(r.size(), kJournalFrameBytes + 8);
  EXPECT_EQ(r[4], 8);
  EXPECT_EQ(r[8], 2);
  EXPECT_EQ(r[9], 9);
}

TEST(JournalFormat, HeaderDecodesAndRefusesDamage) {
  const std::vector<uint8_t> h = HandHeader("vocab-x", 128, 384, 9);
  JournalHeader got;
  EXPECT_EQ(DecodeJournalHeader(h.data(), h.size(), "j", &got), h.size());
  EXPECT_EQ(got.vocabulary_id, "vocab-x");
  EXPECT_EQ(got.V, 128);
  EXPECT_EQ(got.K, 384);
  EXPECT_EQ(got.base_next_id, 9u);

  std::vector<uint8_t> bad = h;
  bad[0] = 'X';
  EXPECT_VPR_ERROR(DecodeJournalHeader(bad.data(), bad.size(), "j", &got), "bad magic");
  EXPECT_EQ(got.version, 2u);
  const std::vector<uint8_t> old = HandHeader("vocab-x", 128, 384, 9, 1);
  EXPECT_EQ(DecodeJournalHeader(old.data(), old.size(), "j", &got), old.size());
  EXPECT_EQ(got.version, 1u);
  const std::vector<uint8_t> future = HandHeader("vocab-x", 128, 384, 9, 3);
  EXPECT_VPR_ERROR(DecodeJournalHeader(future.data(), future.size(), "j", &got), "version 3", "versions 1 to 2");
  bad = h;
  bad[17] ^= 1;  // inside the vocabulary id (bytes 16..22)
  EXPECT_VPR_ERROR(DecodeJournalHeader(bad.data(), bad.size(), "j", &got), "checksum mismatch");
  EXPECT_VPR_ERROR(DecodeJournalHeader(h.data(), h.size() - 1, "j", &got), "truncated");
  EXPECT_VPR_ERROR(DecodeJournalHeader(h.data(), 0, "j", &got), "empty");
}

TEST(JournalFormat, LargestPayloadIsTheBiggestPossibleAdd) {
  // 8 id + (4 + 4096) source + 8 frame + 8 stamp + (4 + 4096) frame_id + (4 + 4128) key
  // + (4 + 2^20) metadata + 8 region count and code size + 1024 x (4 + 256) regions
  // + 4 nwords + 4V + 4VK.
  EXPECT_EQ(MaxJournalPayloadBytes(2, 3),
            8u + 4100 + 16 + 4100 + 4132 + 4 + 1048576 + 8 + 1024 * 260 + 4 + 8 + 24);
  ReferenceInfo info = InfoWithId(1, 3);
  info.source.assign(kMaxSourceLength, 's');
  info.frame_id.assign(kMaxFrameIdLength, 'f');
  info.key.assign(kMaxKeyLength, 'k');
  info.metadata.assign(kMaxMetadataLength, 'm');
  info.regions.count = kMaxSignatureRegions;
  info.regions.code_bytes = kMaxRegionCodeBytes;
  info.regions.boxes.assign(4 * kMaxSignatureRegions, 1);
  info.regions.codes.assign(size_t{kMaxSignatureRegions} * kMaxRegionCodeBytes, 7);
  VladDescriptor d;
  d.V = 2;
  d.K = 3;
  d.words = {0, 1};
  d.values.assign(6, 0.5f);
  EXPECT_EQ(EncodeJournalAdd(info, d).size() - kJournalFrameBytes, MaxJournalPayloadBytes(2, 3));
}

TEST(JournalFormat, PayloadDecodingRefusesWhatNoWriterProduces) {
  const ReferenceInfo info = InfoWithId(2, 4);
  VladDescriptor d = SeededDescriptor(2, kV, kK, 2);
  std::vector<uint8_t> p = HandAddPayload(info, d);
  const JournalRecord back = DecodeJournalPayload(1, p.data(), p.size(), kV, kK);
  EXPECT_EQ(back.info.id, 4u);
  EXPECT_EQ(back.descriptor.words, d.words);
  EXPECT_EQ(back.descriptor.values, d.values);

  std::swap(d.words[0], d.words[1]);  // unsorted words
  p = HandAddPayload(info, d);
  EXPECT_VPR_ERROR(DecodeJournalPayload(1, p.data(), p.size(), kV, kK), "invalid descriptor");
  p = HandAddPayload(InfoWithId(2, 0), SeededDescriptor(2, kV, kK, 2));
  EXPECT_VPR_ERROR(DecodeJournalPayload(1, p.data(), p.size(), kV, kK), "invalid reference id 0");
  p = HandAddPayload(info, SeededDescriptor(2, kV, kK, 2));
  p.push_back(0);
  EXPECT_VPR_ERROR(DecodeJournalPayload(1, p.data(), p.size(), kV, kK), "1 bytes after");
  EXPECT_VPR_ERROR(DecodeJournalPayload(9, p.data(), p.size(), kV, kK), "unknown record type 9");
  HandBytes short_remove;
  short_remove.U32(1);
  EXPECT_VPR_ERROR(DecodeJournalPayload(2, short_remove.b.data(), 4, kV, kK), "truncated");
  // Regions that no writer produces: an empty box, and more regions than the limit.
  ReferenceInfo boxed = InfoWithId(3, 5);
  boxed.regions.count = 1, boxed.regions.code_bytes = 0, boxed.regions.boxes = {4, 4, 0, 1}, boxed.regions.codes = {};
  const VladDescriptor valid = SeededDescriptor(2, kV, kK, 2);
  p = HandAddPayload(boxed, valid);
  EXPECT_VPR_ERROR(DecodeJournalPayload(1, p.data(), p.size(), kV, kK), "reference 5", "empty box");
  boxed.regions.count = kMaxSignatureRegions + 1;
  boxed.regions.boxes.assign(4 * (kMaxSignatureRegions + 1), 1);
  p = HandAddPayload(boxed, valid);
  EXPECT_VPR_ERROR(DecodeJournalPayload(1, p.data(), p.size(), kV, kK), "claims 1025 regions");
}

// A version 1 journal's ADD (no frame_id, key or regions) decodes with the default key.
TEST(JournalFormat, Version1PayloadsDecodeWithTheDefaultKey) {
  ReferenceInfo info = InfoWithId(4, 8);
  info.frame_id.clear();
  info.key.clear();
  info.regions = RegionSignature{};
  const VladDescriptor d = SeededDescriptor(4, kV, kK, 2);
  const std::vector<uint8_t> p = HandAddPayload(info, d, 1);
  const JournalRecord back = DecodeJournalPayload(1, p.data(), p.size(), kV, kK, 1);
  EXPECT_EQ(back.info.id, 8u);
  EXPECT_EQ(back.info.source, info.source);
  EXPECT_EQ(back.info.metadata, info.metadata);
  EXPECT_EQ(back.info.key, info.source + "\n" + std::to_string(info.frame));
  EXPECT_TRUE(back.info.regions.empty());
  EXPECT_EQ(back.descriptor.values, d.values);
  // The same bytes read as version 2 do not parse as a record a writer could have produced.
  EXPECT_THROW(DecodeJournalPayload(1, p.data(), p.size(), kV, kK, 2), Error);
}

TEST(JournalWriter, AppendsAreReadBackInOrderWithTheirBytes) {
  TempDir dir;
  const std::string path = dir.File("journal.log");
  CreateJournalFile(path, kHeader);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  std::vector<std::vector<uint8_t>> records;
  for (uint64_t i = 1; i <= 6; ++i)
    records.push_back(EncodeJournalAdd(InfoWithId(i, i), SeededDescriptor(i, kV, kK, 1 + i % 5)));
  records.push_back(EncodeJournalRemove(3));
  records.push_back(EncodeJournalRemoveSource("robot-1"));
  {
    JournalWriter writer(path, 2);
    // Singles, then the rest as one batch: its sequence numbers continue, the last is returned.
    for (size_t i = 0; i < 3; ++i) EXPECT_EQ(writer.Append(records[i]), i + 1);
    EXPECT_EQ(writer.AppendAll({records.begin() + 3, records.end()}), records.size());
    EXPECT_VPR_ERROR(writer.AppendAll({}), "nothing to append");
    EXPECT_EQ(writer.records(), records.size());
    EXPECT_EQ(writer.size_bytes(), std::filesystem::file_size(path));
  }
  // The file is the header followed by the records, byte for byte.
  std::vector<uint8_t> expected = HandHeader("vocab-j1", kV, kK, 1);
  for (const auto& r : records) expected.insert(expected.end(), r.begin(), r.end());
  EXPECT_EQ(FileBytes(path), expected);

  JournalReader reader(path);
  EXPECT_EQ(reader.header().vocabulary_id, "vocab-j1");
  JournalRecord record;
  for (uint64_t i = 1; i <= 6; ++i) {
    ASSERT_TRUE(reader.Next(&record));
    EXPECT_EQ(record.type, JournalRecordType::kAdd);
    EXPECT_EQ(record.info.id, i);
    EXPECT_EQ(record.info.metadata, SeededInfo(i).metadata);
    EXPECT_EQ(record.descriptor.values, SeededDescriptor(i, kV, kK, 1 + i % 5).values);
  }
  ASSERT_TRUE(reader.Next(&record));
  EXPECT_EQ(record.type, JournalRecordType::kRemove);
  EXPECT_EQ(record.info.id, 3u);
  ASSERT_TRUE(reader.Next(&record));
  EXPECT_EQ(record.type, JournalRecordType::kRemoveSource);
  EXPECT_EQ(record.info.source, "robot-1");
  EXPECT_FALSE(reader.Next(&record));
  EXPECT_TRUE(reader.damages().empty());
  EXPECT_EQ(reader.good_length(), expected.size());
}

// Each thread appends its own numbered records; all must come back, each thread's in its order,
// with sequence numbers 1..N matching the file order.
void AppendConcurrently(int max_syncs_in_flight) {
  TempDir dir;
  const std::string path = dir.File("journal.log");
  CreateJournalFile(path, kHeader);
  constexpr int kThreads = 8, kEach = 20;
  std::vector<std::vector<uint64_t>> seqs(kThreads);
  {
    JournalWriter writer(path, max_syncs_in_flight);
    std::vector<std::thread> threads;
    for (int t = 0; t < kThreads; ++t) {
      threads.emplace_back([&, t] {
        for (int i = 0; i < kEach; ++i) {
          const ReferenceId id = 1 + static_cast<ReferenceId>(t * kEach + i);
          seqs[t].push_back(writer.Append(EncodeJournalAdd(InfoWithId(id, id), SeededDescriptor(id, kV, kK, 2))));
        }
      });
    }
    for (std::thread& t : threads) t.join();
  }
  std::map<uint64_t, ReferenceId> id_of_seq;
  for (int t = 0; t < kThreads; ++t) {
    EXPECT_TRUE(std::is_sorted(seqs[t].begin(), seqs[t].end()));
    for (int i = 0; i < kEach; ++i) id_of_seq[seqs[t][i]] = 1 + static_cast<ReferenceId>(t * kEach + i);
  }
  ASSERT_EQ(id_of_seq.size(), static_cast<size_t>(kThreads * kEach));  // no sequence number twice
  EXPECT_EQ(id_of_seq.begin()->first, 1u);
  EXPECT_EQ(id_of_seq.rbegin()->first, static_cast<uint64_t>(kThreads * kEach));

  JournalReader reader(path);
  JournalRecord record;
  for (uint64_t seq = 1; seq <= kThreads * kEach; ++seq) {
    ASSERT_TRUE(reader.Next(&record)) << "record " << seq;
    EXPECT_EQ(record.info.id, id_of_seq[seq]) << "file order differs from sequence order at " << seq;
    EXPECT_EQ(record.descriptor.values, SeededDescriptor(record.info.id, kV, kK, 2).values);
  }
  EXPECT_FALSE(reader.Next(&record));
  EXPECT_TRUE(reader.damages().empty());
}

TEST(JournalWriter, ConcurrentAppendersOneSyncAtATime) { AppendConcurrently(1); }
TEST(JournalWriter, ConcurrentAppendersOverlappingSyncs) { AppendConcurrently(4); }

TEST(JournalWriter, RefusesWhatIsNotARegularFile) {
  // /dev/full accepts the open and refuses every write, but a failed write could not be taken back.
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full on this system";
  EXPECT_VPR_ERROR(JournalWriter("/dev/full", 1), "journal '/dev/full' is not a regular file");
}

// System calls that fail on demand: a disk that fills up and empties again.
struct FlakyDisk {
  std::atomic<bool> full{false};        // write(2): ENOSPC
  std::atomic<int> short_writes{0};     // write(2): this many more take half the bytes, then ENOSPC
  std::atomic<int> sync_errno{0};       // fdatasync: fails once with this errno
  std::atomic<bool> cut_fails{false};   // ftruncate: EIO
  JournalSystemCalls Calls() {
    JournalSystemCalls real = JournalSystemCalls::Real(), calls;
    calls.write = [this, real](int fd, const void* data, size_t size) -> ssize_t {
      if (short_writes > 0) {
        --short_writes;
        full = true;
        return real.write(fd, data, size / 2);
      }
      if (full) {
        errno = ENOSPC;
        return -1;
      }
      return real.write(fd, data, size);
    };
    calls.fdatasync = [this, real](int fd) {
      const int e = sync_errno.exchange(0);
      if (e != 0) {
        errno = e;
        return -1;
      }
      return real.fdatasync(fd);
    };
    calls.ftruncate = [this, real](int fd, off_t length) {
      if (cut_fails) {
        errno = EIO;
        return -1;
      }
      return real.ftruncate(fd, length);
    };
    return calls;
  }
};

std::vector<uint8_t> HeaderAnd(const std::vector<std::vector<uint8_t>>& records) {
  std::vector<uint8_t> bytes = HandHeader("vocab-j1", kV, kK, 1);
  for (const auto& r : records) bytes.insert(bytes.end(), r.begin(), r.end());
  return bytes;
}

// A full disk refuses the append (JournalRefused: nothing of it in the file) and the writer goes on
// once there is space again, numbering on from the last stored record.
TEST(JournalWriter, AFullDiskRefusesTheAppendAndLaterOnesSucceed) {
  TempDir dir;
  const std::string path = dir.File("j.log");
  CreateJournalFile(path, kHeader);
  FlakyDisk disk;
  JournalWriter writer(path, 2, disk.Calls());
  const std::vector<uint8_t> r1 = EncodeJournalRemove(1), r2 = EncodeJournalRemove(2), r3 = EncodeJournalRemove(3);
  EXPECT_EQ(writer.Append(r1), 1u);
  disk.full = true;
  try {
    writer.Append(r2);
    ADD_FAILURE() << "the append was not refused";
  } catch (const JournalRefused& e) {
    EXPECT_TRUE(testing::Contains(e.what(), "journal '" + path + "': write failed: No space left on device"))
        << e.what();
    EXPECT_TRUE(testing::Contains(e.what(), "was not stored")) << e.what();
  }
  EXPECT_VPR_ERROR(writer.AppendAll({r2, r3}), "No space left on device");
  EXPECT_EQ(FileBytes(path), HeaderAnd({r1}));
  EXPECT_EQ(writer.records(), 1u);
  disk.full = false;
  EXPECT_EQ(writer.Append(r3), 2u);
  EXPECT_EQ(writer.AppendAll({r2, r1}), 4u);
  EXPECT_FALSE(writer.poisoned());
  EXPECT_EQ(FileBytes(path), HeaderAnd({r1, r3, r2, r1}));
  EXPECT_EQ(writer.size_bytes(), FileBytes(path).size());
}

TEST(JournalWriter, APartialWriteIsTakenBack) {
  TempDir dir;
  const std::string path = dir.File("j.log");
  CreateJournalFile(path, kHeader);
  FlakyDisk disk;
  JournalWriter writer(path, 1, disk.Calls());
  const std::vector<uint8_t> a = EncodeJournalAdd(InfoWithId(1, 1), SeededDescriptor(1, kV, kK, 3));
  EXPECT_EQ(writer.Append(a), 1u);
  disk.short_writes = 1;  // half the record reaches the file, then the disk is full
  EXPECT_THROW(writer.Append(a), JournalRefused);
  EXPECT_EQ(FileBytes(path), HeaderAnd({a}));
  disk.full = false;
  EXPECT_EQ(writer.Append(a), 2u);
  EXPECT_EQ(FileBytes(path), HeaderAnd({a, a}));
}

// A full disk reported by fdatasync: the file is cut back to the last record a sync covered.
TEST(JournalWriter, AFullDiskAtSyncCutsBackToTheLastDurableRecord) {
  TempDir dir;
  const std::string path = dir.File("j.log");
  CreateJournalFile(path, kHeader);
  FlakyDisk disk;
  JournalWriter writer(path, 3, disk.Calls());
  const std::vector<uint8_t> r1 = EncodeJournalRemove(1), r2 = EncodeJournalRemove(2), r3 = EncodeJournalRemove(3);
  EXPECT_EQ(writer.Append(r1), 1u);
  disk.sync_errno = ENOSPC;
  EXPECT_VPR_ERROR(writer.Append(r2), "fdatasync failed: No space left on device", "cut back to its last durable record");
  EXPECT_EQ(FileBytes(path), HeaderAnd({r1}));
  EXPECT_EQ(writer.Append(r3), 2u);
  EXPECT_EQ(FileBytes(path), HeaderAnd({r1, r3}));
  EXPECT_FALSE(writer.poisoned());
}

// An I/O error at sync (the kernel may have dropped the data) or a take-back that fails leave the
// file in doubt: every later append is refused (vpr::Error, not JournalRefused).
TEST(JournalWriter, AnIoErrorOrAFailedTakeBackPoisons) {
  TempDir dir;
  FlakyDisk eio;
  CreateJournalFile(dir.File("eio.log"), kHeader);
  JournalWriter a(dir.File("eio.log"), 1, eio.Calls());
  eio.sync_errno = EIO;
  try {
    a.Append(EncodeJournalRemove(1));
    ADD_FAILURE() << "not refused";
  } catch (const JournalRefused&) {
    ADD_FAILURE() << "an append in doubt was reported as not stored";
  } catch (const Error& e) {
    EXPECT_TRUE(testing::Contains(e.what(), "fdatasync failed: Input/output error")) << e.what();
    EXPECT_TRUE(testing::Contains(e.what(), "refused until a checkpoint")) << e.what();
  }
  EXPECT_VPR_ERROR(a.Append(EncodeJournalRemove(2)), "Input/output error");
  EXPECT_TRUE(a.poisoned());

  FlakyDisk stuck;
  CreateJournalFile(dir.File("stuck.log"), kHeader);
  JournalWriter b(dir.File("stuck.log"), 1, stuck.Calls());
  stuck.full = true;
  stuck.cut_fails = true;
  EXPECT_VPR_ERROR(b.Append(EncodeJournalRemove(1)), "could not be taken back");
  stuck.full = false;
  EXPECT_VPR_ERROR(b.Append(EncodeJournalRemove(2)), "refused until a checkpoint");
}

// Many appenders while the disk fills and empties (writes and syncs), each retrying what is refused:
// every append that returned is in the file once, in the order of its sequence number, with no gap;
// no refused attempt is.
TEST(JournalWriter, ConcurrentAppendersOnAFlakyDiskKeepExactlyTheStoredRecords) {
  TempDir dir;
  const std::string path = dir.File("j.log");
  CreateJournalFile(path, kHeader);
  FlakyDisk disk;
  constexpr int kThreads = 6, kEach = 40;
  std::mutex m;
  std::map<uint64_t, ReferenceId> stored;  // sequence number -> id of the REMOVE record
  std::atomic<int> refused{0};
  {
    JournalWriter writer(path, 3, disk.Calls());
    std::atomic<bool> done{false};
    std::thread weather([&] {
      for (int i = 0; !done; ++i) {
        disk.full = i % 4 == 1;
        if (i % 7 == 3) disk.sync_errno = ENOSPC;
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
      disk.full = false;
    });
    std::vector<std::thread> threads;
    for (int t = 0; t < kThreads; ++t) {
      threads.emplace_back([&, t] {
        for (int i = 0; i < kEach; ++i) {
          const ReferenceId id = 1 + static_cast<ReferenceId>(t * kEach + i);
          for (int attempt = 0;; ++attempt) {  // as a client does: again until it is stored
            ASSERT_LT(attempt, 100000) << "never stored";
            try {
              const uint64_t seq = writer.Append(EncodeJournalRemove(id));
              std::lock_guard<std::mutex> lock(m);
              EXPECT_TRUE(stored.emplace(seq, id).second) << "sequence number " << seq << " returned twice";
              break;
            } catch (const JournalRefused&) {
              ++refused;
            }
          }
        }
      });
    }
    for (std::thread& t : threads) t.join();
    done = true;
    weather.join();
    EXPECT_FALSE(writer.poisoned());
  }
  JournalReader reader(path);
  JournalRecord record;
  uint64_t seq = 0;
  while (reader.Next(&record)) {
    ++seq;
    ASSERT_EQ(stored.count(seq), 1u) << "record " << seq << " in the file was never acknowledged";
    EXPECT_EQ(record.info.id, stored[seq]) << "file order differs from sequence order at " << seq;
  }
  EXPECT_TRUE(reader.damages().empty());
  EXPECT_EQ(seq, stored.size());
  EXPECT_EQ(stored.size(), static_cast<size_t>(kThreads * kEach));
  EXPECT_GT(refused, 0) << "the disk never filled while appending";
  std::printf("%zu appends stored, %d attempts refused by the full disk\n", stored.size(), refused.load());
}

TEST(JournalWriter, RefusesAMissingFileAndBadOptions) {
  TempDir dir;
  EXPECT_VPR_ERROR(JournalWriter(dir.File("absent.log"), 1), "cannot open journal", "absent.log");
  CreateJournalFile(dir.File("j.log"), kHeader);
  EXPECT_VPR_ERROR(JournalWriter(dir.File("j.log"), 0), "max_syncs_in_flight");
}

}  // namespace
}  // namespace vpr
