#include "io/descriptor_file.h"

#include <algorithm>
#include <cstring>

#include "io/byte_io.h"
#include "io/input_file.h"
#include "util/check.h"

namespace vpr {

namespace {
constexpr char kMagic[8] = {'V', 'P', 'R', 'D', 'E', 'S', 'C', 'S'};
constexpr uint32_t kVersion = 2;  // 2: region signatures after the descriptors; 1 still read
constexpr size_t kMaxName = 4096;

// Version 2's tail: the region code's name, then (when not empty) one signature per descriptor.
void ReadSignatures(ByteReader& r, const std::string& what, DescriptorSet& set) {
  set.region_code = r.String(kMaxName);
  if (set.region_code.empty()) return;
  for (size_t i = 0; i < set.descriptors.size(); ++i) {
    RegionSignature g;
    const uint32_t count = r.U32(), code_bytes = r.U32();
    VPR_CHECK(count <= static_cast<uint32_t>(kMaxSignatureRegions) &&
                  code_bytes <= static_cast<uint32_t>(kMaxRegionCodeBytes),
              what, ": signature ", i, " ('", set.names[i], "') claims ", count, " regions of ", code_bytes,
              "-byte codes (at most ", kMaxSignatureRegions, " of ", kMaxRegionCodeBytes, ")");
    const size_t bytes = static_cast<size_t>(count) * (4 + code_bytes);
    VPR_CHECK(bytes <= r.remaining(), what, ": signature ", i, " ('", set.names[i], "') needs ", bytes,
              " bytes, the file has ", r.remaining(), " left (truncated or corrupt)");
    g.count = static_cast<int>(count);
    g.code_bytes = static_cast<int>(code_bytes);
    g.boxes.resize(static_cast<size_t>(count) * 4);
    g.codes.resize(static_cast<size_t>(count) * code_bytes);
    r.Bytes(g.boxes.data(), g.boxes.size());
    r.Bytes(g.codes.data(), g.codes.size());
    try {
      g.Validate();
    } catch (const Error& e) {
      Fail(what, ": signature ", i, " ('", set.names[i], "'): ", e.what());
    }
    set.signatures.push_back(std::move(g));
  }
}

}  // namespace

void WriteDescriptorSet(const std::string& path, const DescriptorSet& set) {
  VPR_CHECK(set.names.size() == set.descriptors.size(), "descriptor set: ", set.names.size(), " names for ",
            set.descriptors.size(), " descriptors");
  VPR_CHECK(set.signatures.empty() || set.signatures.size() == set.descriptors.size(), "descriptor set: ",
            set.signatures.size(), " region signatures for ", set.descriptors.size(), " descriptors");
  VPR_CHECK(set.signatures.empty() == set.region_code.empty(), "descriptor set: region code '", set.region_code,
            "' with ", set.signatures.size(), " signatures (a code needs signatures and signatures a code)");
  ByteWriter w;
  w.Bytes(kMagic, sizeof kMagic);
  w.U32(kVersion);
  w.String(set.vocabulary_id);
  w.String(set.normalization);
  w.U32(static_cast<uint32_t>(set.V));
  w.U32(static_cast<uint32_t>(set.K));
  w.U32(static_cast<uint32_t>(set.descriptors.size()));
  for (size_t i = 0; i < set.descriptors.size(); ++i) {
    const VladDescriptor& d = set.descriptors[i];
    VPR_CHECK(d.V == set.V && d.K == set.K, "descriptor set: descriptor ", i, " has V=", d.V, " K=", d.K,
              ", the set V=", set.V, " K=", set.K);
    w.String(set.names[i]);
    w.U32(static_cast<uint32_t>(d.words.size()));
    for (WordId u : d.words) w.I32(u);
    w.Floats(d.values.data(), d.values.size());
  }
  w.String(set.region_code);
  for (size_t i = 0; i < set.signatures.size(); ++i) {
    const RegionSignature& g = set.signatures[i];
    try {
      g.Validate();
    } catch (const Error& e) {
      Fail("descriptor set: signature ", i, " ('", set.names[i], "'): ", e.what());
    }
    w.U32(static_cast<uint32_t>(g.count));
    w.U32(static_cast<uint32_t>(g.code_bytes));
    w.Bytes(g.boxes.data(), g.boxes.size());
    w.Bytes(g.codes.data(), g.codes.size());
  }
  w.U32(Crc32(w.bytes().data(), w.bytes().size()));
  WriteFileAtomically(path, w.bytes());
}

namespace {

// magic, version, vocabulary id, normalisation, V, K, count.
constexpr size_t kMaxHeaderBytes = sizeof kMagic + 4 + (4 + kMaxName) * 2 + 4 * 3;
// Smallest descriptor: an empty name and no words.
constexpr size_t kMinDescriptorBytes = 4 + 4;

// Parses the header from the front of the file (`size` bytes present, of `file_size`): magic and
// version first, so that another kind of file or version is named as such, not as corruption.
DescriptorSet ParseHeader(ByteReader& r, size_t size, uint64_t file_size, const std::string& what, uint32_t* version,
                          uint32_t* count) {
  VPR_CHECK(size > 0, what, ": empty file (0 bytes), not a descriptor file");
  char magic[sizeof kMagic] = {};
  const size_t have = std::min(size, sizeof kMagic);
  r.Bytes(magic, have);
  VPR_CHECK(std::memcmp(magic, kMagic, have) == 0, what, ": not a vpr descriptor file (bad magic)");
  VPR_CHECK(size >= sizeof kMagic + 4, what, ": truncated (", size,
            " bytes; the magic and version alone take 12): an interrupted copy?");
  *version = r.U32();
  VPR_CHECK(*version == 1 || *version == kVersion, what, ": descriptor file format version ", *version,
            " is not supported (this build reads versions 1 and ", kVersion, ")");
  DescriptorSet set;
  set.vocabulary_id = r.String(kMaxName);
  set.normalization = r.String(kMaxName);
  set.V = static_cast<int>(r.U32());
  set.K = static_cast<int>(r.U32());
  *count = r.U32();
  VPR_CHECK(set.V > 0 && set.K > 0 && set.V <= (1 << 16) && set.K <= (1 << 16), what, ": implausible V=", set.V,
            " K=", set.K);
  const uint64_t header = size - r.remaining();
  VPR_CHECK(file_size >= header + 4, what, ": truncated (", file_size, " bytes, no room for the checksum)");
  VPR_CHECK(*count <= (file_size - header - 4) / kMinDescriptorBytes, what, ": count ", *count,
            " exceeds the file size (", file_size, " bytes; corrupt file?)");
  return set;
}

}  // namespace

DescriptorSet ParseDescriptorSet(const std::vector<uint8_t>& bytes, const std::string& what) {
  ByteReader header(bytes.data(), bytes.size(), what);
  uint32_t version = 0, count = 0;
  DescriptorSet set = ParseHeader(header, bytes.size(), bytes.size(), what, &version, &count);
  const uint32_t stored = ByteReader(bytes.data() + bytes.size() - 4, 4, what).U32();
  VPR_CHECK(Crc32(bytes.data(), bytes.size() - 4) == stored, what, ": checksum mismatch; the file is corrupt");
  const size_t body = bytes.size() - header.remaining();
  ByteReader r(bytes.data() + body, bytes.size() - body - 4, what);
  for (uint32_t i = 0; i < count; ++i) {
    set.names.push_back(r.String(kMaxName));
    VladDescriptor d;
    d.V = set.V;
    d.K = set.K;
    const uint32_t nw = r.U32();
    VPR_CHECK(nw <= static_cast<uint32_t>(set.V), what, ": descriptor ", i, " claims ", nw, " words of V=", set.V);
    VPR_CHECK(static_cast<uint64_t>(nw) * (4 + 4 * static_cast<uint64_t>(set.K)) <= r.remaining(), what,
              ": truncated in descriptor ", i, " (", nw, " words of K=", set.K, ", ", r.remaining(), " bytes left)");
    d.words.resize(nw);
    for (auto& u : d.words) u = r.I32();
    d.values.resize(static_cast<size_t>(nw) * set.K);
    r.Floats(d.values.data(), d.values.size());
    try {
      d.Validate();
    } catch (const Error& e) {
      Fail(what, ": descriptor ", i, " ('", set.names.back(), "'): ", e.what());
    }
    set.descriptors.push_back(std::move(d));
  }
  if (version >= 2) ReadSignatures(r, what, set);
  VPR_CHECK(r.remaining() == 0, what, ": ", r.remaining(), " unexpected trailing bytes");
  return set;
}

DescriptorSet ReadDescriptorSet(const std::string& path) {
  const InputFile file(path, "descriptor file '" + path + "'");
  // Magic, version and count first: the file is read whole only when it can be what it claims.
  const std::vector<uint8_t> head = file.ReadPrefix(kMaxHeaderBytes);
  ByteReader r(head.data(), head.size(), file.what());
  uint32_t version = 0, count = 0;
  ParseHeader(r, head.size(), file.size(), file.what(), &version, &count);
  return ParseDescriptorSet(file.ReadAll(), file.what());
}

}  // namespace vpr
