// What an encoded image says about itself before it is decoded: its format and its size in pixels,
// so that a decompression bomb (a few MB that decode to gigabytes) is refused before any pixel is
// allocated.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace vpr {

struct ImageHeader {
  std::string format;  // "JPEG", "PNG", "BMP", "PNM", "TIFF"
  uint64_t width = 0;
  uint64_t height = 0;
  uint64_t pixels() const { return width * height; }
};

// Reads the header of an encoded image: JPEG (libjpeg's jpeg_read_header), TIFF (libtiff, the first
// directory), and PNG, BMP, PNM (P1-P6) from the fixed fields their specifications put at the
// start. Returns false with the reason in `error` when the data are none of these, or their header
// is cut short or inconsistent. Never allocates in proportion to the size the header claims.
bool ReadImageHeader(const uint8_t* data, size_t size, ImageHeader* header, std::string* error);

}  // namespace vpr
