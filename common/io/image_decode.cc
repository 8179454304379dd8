#include "io/image_decode.h"

#include <csetjmp>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "io/image_header.h"
#include "io/input_file.h"
#include "util/check.h"

// jpeglib.h needs size_t and FILE declared first.
#include <jpeglib.h>

namespace vpr {

namespace {

DecodedImage Failure(std::string why) {
  DecodedImage d;
  d.error = std::move(why);
  return d;
}

struct JpegCheck {
  jpeg_error_mgr manager;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
  bool warned;
};

void CheckErrorExit(j_common_ptr info) {
  auto* check = reinterpret_cast<JpegCheck*>(info->err);
  (*info->err->format_message)(info, check->message);
  std::longjmp(check->jump, 1);
}

// libjpeg's warnings (level -1) are what it says about damaged data it decodes anyway; the first
// one is kept and ends the check (trace messages, levels >= 0, are not warnings).
void CheckMessage(j_common_ptr info, int level) {
  auto* check = reinterpret_cast<JpegCheck*>(info->err);
  if (level >= 0 || check->warned) return;
  (*info->err->format_message)(info, check->message);
  check->warned = true;
  std::longjmp(check->jump, 1);
}

// Reads the whole JPEG through libjpeg at 1/8 scale (the entropy-coded data are all decoded, where
// truncation and corruption show, but the inverse DCT is next to nothing); "" when it reads cleanly.
std::string JpegDamage(const uint8_t* data, size_t size) {
  jpeg_decompress_struct info;
  JpegCheck check;
  info.err = jpeg_std_error(&check.manager);
  check.manager.error_exit = CheckErrorExit;
  check.manager.emit_message = CheckMessage;
  check.message[0] = '\0';
  check.warned = false;
  JSAMPARRAY row = nullptr;
  // Nothing with a destructor lives between setjmp and a longjmp to it.
  if (setjmp(check.jump) != 0) {
    jpeg_destroy_decompress(&info);
    return check.message[0] != '\0' ? check.message : "unreadable JPEG data";
  }
  jpeg_create_decompress(&info);
  jpeg_mem_src(&info, data, static_cast<unsigned long>(size));
  jpeg_read_header(&info, TRUE);
  info.scale_num = 1;
  info.scale_denom = 8;
  jpeg_start_decompress(&info);
  row = (*info.mem->alloc_sarray)(reinterpret_cast<j_common_ptr>(&info), JPOOL_IMAGE,
                                  info.output_width * static_cast<JDIMENSION>(info.output_components), 1);
  while (info.output_scanline < info.output_height) jpeg_read_scanlines(&info, row, 1);
  jpeg_finish_decompress(&info);  // reads up to the end marker: trailing damage warns here
  jpeg_destroy_decompress(&info);
  return "";
}

}  // namespace

void CheckMaxPixels(uint64_t max_pixels, const std::string& flag) {
  VPR_CHECK(max_pixels >= 1, flag, " must be at least 1, got ", max_pixels);
}

DecodedImage DecodeImage(const uint8_t* data, size_t size, uint64_t max_pixels, const std::string& what) {
  ImageHeader header;
  std::string error;
  if (!ReadImageHeader(data, size, &header, &error)) return Failure(what + ": " + error);
  if (header.pixels() > max_pixels) {
    return Failure(what + ": " + header.format + " of " + std::to_string(header.width) + "x" +
                   std::to_string(header.height) + " = " + std::to_string(header.pixels()) +
                   " pixels exceeds the limit of " + std::to_string(max_pixels) +
                   " (--max-pixels); not decoded");
  }
  if (header.format == "JPEG") {
    const std::string damage = JpegDamage(data, size);
    if (!damage.empty()) return Failure(what + ": damaged JPEG (" + damage + "); not used");
  }
  if (size > static_cast<size_t>(INT32_MAX)) {
    return Failure(what + ": " + std::to_string(size) + " bytes, too many to decode");
  }
  DecodedImage d;
  try {
    const cv::Mat bytes(1, static_cast<int>(size), CV_8UC1, const_cast<uint8_t*>(data));
    d.image = cv::imdecode(bytes, cv::IMREAD_COLOR);
  } catch (const cv::Exception& e) {
    return Failure(what + ": cannot decode " + header.format + ": " + e.what());
  }
  if (d.image.empty()) return Failure(what + ": cannot decode " + header.format + " (corrupt or truncated data)");
  // What the header promised (turned by a quarter when EXIF says so), or the limit checked above would
  // mean nothing.
  const auto cols = static_cast<uint64_t>(d.image.cols), rows = static_cast<uint64_t>(d.image.rows);
  if (!(cols == header.width && rows == header.height) && !(cols == header.height && rows == header.width)) {
    return Failure(what + ": decoded to " + std::to_string(d.image.cols) + "x" + std::to_string(d.image.rows) +
                   ", but its header says " + std::to_string(header.width) + "x" + std::to_string(header.height));
  }
  return d;
}

DecodedImage ReadImageFile(const std::string& path, uint64_t max_pixels) {
  const std::string what = "image file '" + path + "'";
  std::vector<uint8_t> bytes;
  try {
    const InputFile file(path, what);
    // No image within the limit takes more (8 bytes per pixel: 16-bit RGBA, uncompressed).
    const uint64_t most = max_pixels > (UINT64_MAX >> 4) ? UINT64_MAX : 8 * max_pixels + (uint64_t{1} << 20);
    bytes = file.ReadAll(most);
  } catch (const Error& e) {
    return Failure(e.what());
  }
  return DecodeImage(bytes.data(), bytes.size(), max_pixels, what);
}

}  // namespace vpr
