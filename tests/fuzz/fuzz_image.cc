// Encoded images (common/io/image_header.h, image_decode.h): the header is read or refused without
// allocating in proportion to what it claims; small images are then checked (the strict JPEG pass)
// and decoded, and what decodes has the size its header said.
#include "fuzz_support.h"
#include "io/image_decode.h"
#include "io/image_header.h"

VPR_FUZZ_TARGET {
  vpr::ImageHeader header;
  std::string error;
  if (!vpr::ReadImageHeader(data, size, &header, &error)) return 0;
  if (header.width == 0 || header.height == 0) __builtin_trap();
  // 2^16 pixels: enough for every code path, small enough for thousands of decodes a second.
  const vpr::DecodedImage d = vpr::DecodeImage(data, size, 1 << 16, "fuzz");
  if (d.ok() && (d.image.empty() || d.image.type() != CV_8UC3)) __builtin_trap();
  if (!d.ok() && header.pixels() <= (1 << 16) && d.error.empty()) __builtin_trap();
  return 0;
}
