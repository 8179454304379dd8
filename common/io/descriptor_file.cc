#include "io/descriptor_file.h"

#include <cstring>

#include "io/byte_io.h"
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

DescriptorSet ReadDescriptorSet(const std::string& path) {
  const std::vector<uint8_t> bytes = ReadFileBytes(path);
  const std::string what = "descriptor file '" + path + "'";
  VPR_CHECK(bytes.size() >= sizeof kMagic + 8 && std::memcmp(bytes.data(), kMagic, sizeof kMagic) == 0, what,
            ": not a vpr descriptor file (bad magic)");
  const uint32_t stored = ByteReader(bytes.data() + bytes.size() - 4, 4, what).U32();
  VPR_CHECK(Crc32(bytes.data(), bytes.size() - 4) == stored, what, ": checksum mismatch; the file is corrupt");
  ByteReader r(bytes.data(), bytes.size() - 4, what);
  char magic[8];
  r.Bytes(magic, sizeof magic);
  const uint32_t version = r.U32();
  VPR_CHECK(version == 1 || version == kVersion, what, ": format version ", version,
            " is not supported (this build reads 1 and ", kVersion, ")");
  DescriptorSet set;
  set.vocabulary_id = r.String(kMaxName);
  set.normalization = r.String(kMaxName);
  set.V = static_cast<int>(r.U32());
  set.K = static_cast<int>(r.U32());
  const uint32_t count = r.U32();
  VPR_CHECK(set.V > 0 && set.K > 0 && set.V <= (1 << 16) && set.K <= (1 << 16), what, ": implausible V=", set.V,
            " K=", set.K);
  VPR_CHECK(count <= r.remaining() / 8, what, ": count ", count, " exceeds the file size (corrupt file?)");
  for (uint32_t i = 0; i < count; ++i) {
    set.names.push_back(r.String(kMaxName));
    VladDescriptor d;
    d.V = set.V;
    d.K = set.K;
    const uint32_t nw = r.U32();
    VPR_CHECK(nw <= static_cast<uint32_t>(set.V), what, ": descriptor ", i, " claims ", nw, " words of V=", set.V);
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

}  // namespace vpr
