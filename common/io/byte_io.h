// Little-endian binary encoding with bounded, checked reads (FAISS io_macros style), shared by every
// file format of the project. A reader never allocates more than the bytes it still holds.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "io/atomic_file.h"  // WriteFileAtomically, for the users of the whole-file helpers
#include "io/input_file.h"   // ReadFileBytes, InputFile

namespace vpr {

// CRC-32 (zlib's polynomial) of a byte range.
uint32_t Crc32(const void* data, size_t size, uint32_t previous = 0);
// The CRC-32 of A followed by B, from CRC(A), CRC(B) and B's length (zlib's crc32_combine).
uint32_t Crc32Combine(uint32_t first, uint32_t second, uint64_t second_length);

class ByteWriter {
 public:
  void U32(uint32_t v);
  void I32(int32_t v) { U32(static_cast<uint32_t>(v)); }
  void U64(uint64_t v);
  void F32(float v);
  void F64(double v);
  void String(const std::string& s);  // u32 length + bytes
  void Floats(const float* v, size_t n);
  void Bytes(const void* data, size_t n);
  const std::vector<uint8_t>& bytes() const { return bytes_; }
  std::vector<uint8_t>& bytes() { return bytes_; }

 private:
  std::vector<uint8_t> bytes_;
};

// Every read throws vpr::Error naming `what` (e.g. the file) when the data run out.
class ByteReader {
 public:
  ByteReader(const uint8_t* data, size_t size, std::string what) : p_(data), end_(data + size), what_(std::move(what)) {}
  uint32_t U32();
  int32_t I32() { return static_cast<int32_t>(U32()); }
  uint64_t U64();
  float F32();
  double F64();
  std::string String(size_t max_length);
  void Floats(float* out, size_t n);
  void Bytes(void* out, size_t n);
  size_t remaining() const { return static_cast<size_t>(end_ - p_); }

 private:
  void Need(size_t n) const;
  const uint8_t* p_;
  const uint8_t* end_;
  std::string what_;
};

}  // namespace vpr
