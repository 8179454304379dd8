#include "io/byte_io.h"

#include <zlib.h>

#include <algorithm>
#include <cstring>

#include "util/check.h"

namespace vpr {

uint32_t Crc32Combine(uint32_t first, uint32_t second, uint64_t second_length) {
  return static_cast<uint32_t>(crc32_combine(first, second, static_cast<z_off_t>(second_length)));
}

uint32_t Crc32(const void* data, size_t size, uint32_t previous) {
  uLong crc = previous;
  const auto* p = static_cast<const Bytef*>(data);
  while (size > 0) {  // zlib takes uInt lengths
    const uInt chunk = static_cast<uInt>(std::min<size_t>(size, 1u << 30));
    crc = crc32(crc, p, chunk);
    p += chunk;
    size -= chunk;
  }
  return static_cast<uint32_t>(crc);
}

void ByteWriter::U32(uint32_t v) {
  for (int i = 0; i < 4; ++i) bytes_.push_back(static_cast<uint8_t>(v >> (8 * i)));
}
void ByteWriter::U64(uint64_t v) {
  for (int i = 0; i < 8; ++i) bytes_.push_back(static_cast<uint8_t>(v >> (8 * i)));
}
void ByteWriter::F32(float v) {
  uint32_t u;
  std::memcpy(&u, &v, 4);
  U32(u);
}
void ByteWriter::F64(double v) {
  uint64_t u;
  std::memcpy(&u, &v, 8);
  U64(u);
}
void ByteWriter::String(const std::string& s) {
  U32(static_cast<uint32_t>(s.size()));
  Bytes(s.data(), s.size());
}
namespace {
// The files are little-endian IEEE 754; on a little-endian host a float array is already its bytes
// (one copy instead of four byte pushes per value: snapshots of gigabytes are mostly floats).
constexpr bool kLittleEndianHost = __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__;
}  // namespace

void ByteWriter::Floats(const float* v, size_t n) {
  if (kLittleEndianHost) {
    Bytes(v, n * sizeof(float));
    return;
  }
  for (size_t i = 0; i < n; ++i) F32(v[i]);
}
void ByteWriter::Bytes(const void* data, size_t n) {
  const auto* p = static_cast<const uint8_t*>(data);
  bytes_.insert(bytes_.end(), p, p + n);
}

void ByteReader::Need(size_t n) const {
  VPR_CHECK(remaining() >= n, what_, ": truncated (needed ", n, " more bytes, ", remaining(), " left)");
}
uint32_t ByteReader::U32() {
  Need(4);
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<uint32_t>(p_[i]) << (8 * i);
  p_ += 4;
  return v;
}
uint64_t ByteReader::U64() {
  Need(8);
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<uint64_t>(p_[i]) << (8 * i);
  p_ += 8;
  return v;
}
float ByteReader::F32() {
  const uint32_t u = U32();
  float v;
  std::memcpy(&v, &u, 4);
  return v;
}
double ByteReader::F64() {
  const uint64_t u = U64();
  double v;
  std::memcpy(&v, &u, 8);
  return v;
}
std::string ByteReader::String(size_t max_length) {
  const uint32_t n = U32();
  VPR_CHECK(n <= max_length, what_, ": string of ", n, " bytes exceeds the limit of ", max_length, " (corrupt file?)");
  Need(n);
  std::string s(reinterpret_cast<const char*>(p_), n);
  p_ += n;
  return s;
}
void ByteReader::Floats(float* out, size_t n) {
  VPR_CHECK(n <= remaining() / 4, what_, ": truncated (needed ", n, " floats, ", remaining(), " bytes left)");
  if (kLittleEndianHost) {
    Bytes(out, n * sizeof(float));
    return;
  }
  for (size_t i = 0; i < n; ++i) out[i] = F32();
}
void ByteReader::Bytes(void* out, size_t n) {
  Need(n);
  if (n == 0) return;  // `out` may then be null (an empty vector's data()): memcpy must not see it
  std::memcpy(out, p_, n);
  p_ += n;
}

}  // namespace vpr
