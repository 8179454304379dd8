// A hand CDR writer for the wire tests: little-endian plain CDR (XCDR1) as the DDS specification
// lays it out (encapsulation 00 01 00 00, every scalar aligned to its size from the end of the
// encapsulation, strings as uint32 length + bytes + NUL, sequences as uint32 count + elements),
// written here independently of fastcdr so that the decoders are tested against the format, not
// against themselves.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace vpr::idl_testing {

class CdrWriter {
 public:
  CdrWriter() : bytes_{0x00, 0x01, 0x00, 0x00} {}

  CdrWriter& U8(uint8_t v) { return Put(&v, 1); }
  CdrWriter& Bool(bool v) { return U8(v ? 1 : 0); }
  CdrWriter& U16(uint16_t v) { return Put(&v, 2); }
  CdrWriter& U32(uint32_t v) { return Put(&v, 4); }
  CdrWriter& I32(int32_t v) { return Put(&v, 4); }
  CdrWriter& U64(uint64_t v) { return Put(&v, 8); }
  CdrWriter& I64(int64_t v) { return Put(&v, 8); }
  CdrWriter& F32(float v) { return Put(&v, 4); }
  CdrWriter& String(const std::string& s) {
    U32(static_cast<uint32_t>(s.size() + 1));
    bytes_.insert(bytes_.end(), s.begin(), s.end());
    bytes_.push_back(0);
    return *this;
  }
  // A sequence's count (its elements follow through the other calls).
  CdrWriter& Count(uint32_t n) { return U32(n); }
  // Raw bytes, unaligned (a cut or trailing garbage).
  CdrWriter& Raw(const std::vector<uint8_t>& b) {
    bytes_.insert(bytes_.end(), b.begin(), b.end());
    return *this;
  }

  const std::vector<uint8_t>& bytes() const { return bytes_; }
  size_t size() const { return bytes_.size(); }
  // The payload without its last `n` bytes.
  std::vector<uint8_t> Cut(size_t n) const { return {bytes_.begin(), bytes_.end() - static_cast<long>(n)}; }

 private:
  // Aligned to its size from the end of the 4-byte encapsulation; the host is little-endian (x86).
  CdrWriter& Put(const void* v, size_t size) {
    while ((bytes_.size() - 4) % size != 0) bytes_.push_back(0);
    const auto* p = static_cast<const uint8_t*>(v);
    bytes_.insert(bytes_.end(), p, p + size);
    return *this;
  }

  std::vector<uint8_t> bytes_;
};

}  // namespace vpr::idl_testing
