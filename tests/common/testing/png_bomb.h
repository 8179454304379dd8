// A PNG decompression bomb built in microseconds: a grey image of width x height black pixels whose
// zlib stream repeats one compressed row (each row is deflated after a full flush, so every row's
// compressed bytes are the same) — a 30000 x 30000 image in about 1.7 MB that decodes to 900 MB of
// grey (2.7 GB as BGR).
#pragma once

#include <zlib.h>

#include <cstdint>
#include <string>
#include <vector>

namespace vpr::testing {

namespace png_bomb_detail {
inline void Be32(std::vector<uint8_t>& b, uint32_t v) {
  for (int i = 3; i >= 0; --i) b.push_back(static_cast<uint8_t>(v >> (8 * i)));
}
inline void Chunk(std::vector<uint8_t>& png, const char* type, const std::vector<uint8_t>& data) {
  Be32(png, static_cast<uint32_t>(data.size()));
  std::vector<uint8_t> typed(type, type + 4);
  typed.insert(typed.end(), data.begin(), data.end());
  png.insert(png.end(), typed.begin(), typed.end());
  Be32(png, static_cast<uint32_t>(crc32(0, typed.data(), static_cast<uInt>(typed.size()))));
}
// The deflated bytes of one row (filter byte 0 and `width` zeros) after a full flush.
inline std::vector<uint8_t> Deflate(z_stream& z, const std::vector<uint8_t>& row) {
  std::vector<uint8_t> out(row.size() + 1024);
  z.next_in = const_cast<uint8_t*>(row.data());
  z.avail_in = static_cast<uInt>(row.size());
  z.next_out = out.data();
  z.avail_out = static_cast<uInt>(out.size());
  deflate(&z, Z_FULL_FLUSH);
  out.resize(out.size() - z.avail_out);
  return out;
}
}  // namespace png_bomb_detail

inline std::vector<uint8_t> PngBomb(uint32_t width, uint32_t height) {
  using namespace png_bomb_detail;
  std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  std::vector<uint8_t> ihdr;
  Be32(ihdr, width);
  Be32(ihdr, height);
  ihdr.insert(ihdr.end(), {8, 0, 0, 0, 0});  // 8-bit grey, deflate, no filter method, no interlace
  Chunk(png, "IHDR", ihdr);
  z_stream z{};
  deflateInit(&z, Z_BEST_COMPRESSION);
  const std::vector<uint8_t> row(width + 1, 0);
  std::vector<uint8_t> idat = Deflate(z, row);        // zlib header + the first row
  const std::vector<uint8_t> again = Deflate(z, row);  // every later row: these same bytes
  deflateEnd(&z);
  for (uint32_t r = 1; r < height; ++r) idat.insert(idat.end(), again.begin(), again.end());
  idat.insert(idat.end(), {0x03, 0x00});  // final empty fixed-Huffman block
  // Adler-32 of height x (width + 1) zero bytes: a stays 1, b grows by 1 per byte.
  const uint64_t n = static_cast<uint64_t>(height) * (width + 1);
  Be32(idat, static_cast<uint32_t>((n % 65521) << 16 | 1));
  Chunk(png, "IDAT", idat);
  Chunk(png, "IEND", {});
  return png;
}

}  // namespace vpr::testing
