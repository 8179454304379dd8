#include "db/journal_reader.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "db/journal.h"
#include "util/check.h"

namespace vpr {

namespace {

std::string Hex(uint32_t v) {
  char s[16];
  std::snprintf(s, sizeof s, "0x%08x", v);
  return s;
}

uint32_t U32At(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | static_cast<uint32_t>(p[1]) << 8 | static_cast<uint32_t>(p[2]) << 16 |
         static_cast<uint32_t>(p[3]) << 24;
}

}  // namespace

JournalReader::JournalReader(const std::string& path) : path_(path) {
  const std::string what = "journal '" + path + "'";
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  VPR_CHECK(fd_ >= 0, "cannot open ", what, " for reading: ", std::strerror(errno));
  struct stat st;
  if (::fstat(fd_, &st) != 0) {
    const int e = errno;
    ::close(fd_);
    Fail("cannot stat ", what, ": ", std::strerror(e));
  }
  file_size_ = static_cast<uint64_t>(st.st_size);
  std::vector<uint8_t> head(std::min<uint64_t>(file_size_, MaxJournalHeaderBytes()));
  try {
    VPR_CHECK(Read(0, head.data(), head.size()), "cannot read ", what, ": ", std::strerror(errno));
    good_length_ = DecodeJournalHeader(head.data(), head.size(), what, &header_);
  } catch (...) {
    ::close(fd_);
    throw;
  }
}

JournalReader::~JournalReader() { ::close(fd_); }

bool JournalReader::Read(uint64_t offset, void* out, size_t size) {
  auto* p = static_cast<uint8_t*>(out);
  while (size > 0) {
    const ssize_t r = ::pread(fd_, p, size, static_cast<off_t>(offset));
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) {
      if (r == 0) errno = EIO;  // the file shrank under us
      return false;
    }
    p += r;
    offset += static_cast<uint64_t>(r);
    size -= static_cast<size_t>(r);
  }
  return true;
}

bool JournalReader::Damaged(bool torn, std::string reason) {
  JournalDamage d;
  d.offset = good_length_;
  d.dropped_bytes = file_size_ - good_length_;
  d.torn = torn;
  d.reason = std::move(reason);
  d.message = "journal '" + path_ + "': " + (torn ? "torn tail" : "damaged record") + " at byte " +
              std::to_string(d.offset) + ": " + d.reason + "; dropping " + std::to_string(d.dropped_bytes) +
              " bytes from there to the end of the file" +
              (torn ? " (an append interrupted by a crash; it was never acknowledged)"
                    : " (any good records after it are lost with it)");
  damage_ = std::move(d);
  return false;
}

bool JournalReader::Next(JournalRecord* record) {
  if (damage_) return false;
  const uint64_t offset = good_length_;
  const uint64_t left = file_size_ - offset;
  if (left == 0) return false;
  if (left < kJournalFrameBytes) {
    return Damaged(true, "record header cut short (" + std::to_string(left) + " of " +
                             std::to_string(kJournalFrameBytes) + " bytes)");
  }
  uint8_t frame[kJournalFrameBytes];
  VPR_CHECK(Read(offset, frame, sizeof frame), "cannot read journal '", path_, "': ", std::strerror(errno));
  const uint32_t stored_crc = U32At(frame);
  const uint32_t length = U32At(frame + 4);
  const uint8_t type = frame[8];
  const uint64_t max_length = MaxJournalPayloadBytes(header_.V, header_.K);
  if (length > max_length) {
    return Damaged(false, "record length " + std::to_string(length) + " exceeds the largest possible record (" +
                              std::to_string(max_length) + " bytes for V=" + std::to_string(header_.V) +
                              " K=" + std::to_string(header_.K) + ")");
  }
  if (left - kJournalFrameBytes < length) {
    return Damaged(true, "record payload cut short (" + std::to_string(left - kJournalFrameBytes) + " of " +
                             std::to_string(length) + " bytes)");
  }
  payload_.resize(length);
  VPR_CHECK(Read(offset + kJournalFrameBytes, payload_.data(), length), "cannot read journal '", path_,
            "': ", std::strerror(errno));
  const uint32_t crc = JournalRecordCrc(static_cast<JournalRecordType>(type), payload_.data(), length);
  const bool last = left - kJournalFrameBytes == length;
  if (crc != stored_crc) {
    // A record ending exactly at the end of the file with a bad CRC is what a crash leaves when the
    // file's size reached the disk but some of its data did not: torn, not corrupt.
    return Damaged(last, "CRC mismatch (stored " + Hex(stored_crc) + ", computed " + Hex(crc) + ")");
  }
  try {
    *record = DecodeJournalPayload(type, payload_.data(), length, header_.V, header_.K, header_.version);
  } catch (const Error& e) {
    return Damaged(false, std::string("undecodable record: ") + e.what());
  }
  good_length_ = offset + kJournalFrameBytes + length;
  return true;
}

size_t ApplyJournalRecord(const JournalRecord& record, ReferenceDatabase& database) {
  switch (record.type) {
    case JournalRecordType::kAdd: {
      ReferenceInfo present;
      if (database.GetInfo(record.info.id, &present)) return 0;
      database.Restore(record.info, record.descriptor);
      return 1;
    }
    case JournalRecordType::kRemove:
      return database.Remove(record.info.id) ? 1 : 0;
    case JournalRecordType::kRemoveSource:
      return database.RemoveSource(record.info.source);
  }
  Fail("journal: cannot apply a record of unknown type ", static_cast<int>(record.type));
}

JournalReplay ReplayJournal(const std::string& path, ReferenceDatabase& database) {
  JournalReader reader(path);
  JournalReplay replay;
  replay.header = reader.header();
  const std::string what = "journal '" + path + "'";
  CheckJournalVocabulary(reader.header(), what, database.vocabulary_id(), database.V(), database.K());
  const ReferenceId base = reader.header().base_next_id, next = database.next_id();
  VPR_CHECK(base <= next, what, " continues a snapshot whose next id is ", base, ", but the snapshot loaded has ",
            next, " (", next == 1 ? "none" : "an older one",
            "): restore the snapshot it belongs to, or move the journal away to start without its changes");
  if (base < next) {
    replay.stale = true;
    replay.kept_bytes = reader.file_size();
    return replay;
  }
  JournalRecord record;
  while (reader.Next(&record)) {
    ++replay.records;
    const size_t changed = ApplyJournalRecord(record, database);
    switch (record.type) {
      case JournalRecordType::kAdd:
        (changed ? replay.adds : replay.skipped_adds) += 1;
        break;
      case JournalRecordType::kRemove:
        replay.removals += changed;
        break;
      case JournalRecordType::kRemoveSource:
        replay.source_removals += changed;
        break;
    }
  }
  replay.damage = reader.damage();
  replay.kept_bytes = reader.good_length();
  if (replay.damage) TruncateFile(path, reader.good_length());
  return replay;
}

}  // namespace vpr
