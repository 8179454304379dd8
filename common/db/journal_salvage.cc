#include "db/journal_salvage.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>

#include "db/journal.h"
#include "io/atomic_file.h"
#include "io/input_file.h"
#include "util/check.h"

namespace vpr {

namespace fs = std::filesystem;

namespace {

std::string UtcStamp() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  ::gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%dT%H%M%SZ", &tm);
  return buf;
}

// `base`, or `base`-2, -3, ... : the first name not taken.
std::string FreeName(const std::string& base) {
  std::string name = base;
  for (int n = 2; fs::exists(fs::symlink_status(name)); ++n) name = base + "-" + std::to_string(n);
  return name;
}

std::string ParentOf(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  return parent.empty() ? "." : parent.string();
}

// Appends bytes [from, to) of `in` to `out`, through a bounded buffer.
void CopyRange(const InputFile& in, uint64_t from, uint64_t to, AtomicFileWriter& out) {
  std::vector<uint8_t> buffer(std::min<uint64_t>(to - from, uint64_t{4} << 20));
  for (uint64_t at = from; at < to;) {
    const size_t n = static_cast<size_t>(std::min<uint64_t>(buffer.size(), to - at));
    in.ReadAt(at, buffer.data(), n);
    out.Write(buffer.data(), n);
    at += n;
  }
}

// A synced copy of bytes [from, end) of `path` at `copy`.
void CopyFile(const std::string& path, uint64_t from, const std::string& copy) {
  const InputFile in(path, "journal '" + path + "'");
  AtomicFileWriter out(copy);
  CopyRange(in, std::min(from, in.size()), in.size(), out);
  out.Commit();
  SyncDirectory(ParentOf(copy));
}

}  // namespace

std::string KeepDamagedJournal(const std::string& path) {
  const std::string copy = FreeName(path + ".damaged-" + UtcStamp());
  // A second name for the same bytes: instant, and no extra space on a disk that may be nearly full.
  if (::link(path.c_str(), copy.c_str()) == 0) {
    SyncDirectory(ParentOf(copy));
    return copy;
  }
  CopyFile(path, 0, copy);
  return copy;
}

std::string KeepCutBytes(const std::string& path, uint64_t offset) {
  const std::string copy = FreeName(path + ".cut-at-" + std::to_string(offset));
  CopyFile(path, offset, copy);
  return copy;
}

void RewriteJournalWithout(const std::string& path, uint64_t header_length, const std::vector<JournalDamage>& damages) {
  const InputFile in(path, "journal '" + path + "'");
  AtomicFileWriter out(path);
  uint64_t at = 0;
  for (const JournalDamage& d : damages) {
    VPR_CHECK(d.offset >= std::max(at, header_length) && d.end >= d.offset && d.end <= in.size(), "journal '", path,
              "': damage at ", d.offset, "..", d.end, " is not in file order");
    CopyRange(in, at, d.offset, out);
    at = d.end;
  }
  CopyRange(in, at, in.size(), out);
  out.Commit();
  SyncDirectory(ParentOf(path));
}

}  // namespace vpr
