#include "io/image_header.h"

#include <tiffio.h>

#include <algorithm>
#include <cctype>
#include <csetjmp>
#include <cstdio>
#include <cstring>

// jpeglib.h needs size_t and FILE declared first.
#include <jpeglib.h>

namespace vpr {

namespace {

uint32_t Be32(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) << 24 | static_cast<uint32_t>(p[1]) << 16 | static_cast<uint32_t>(p[2]) << 8 |
         p[3];
}
uint32_t Le32(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | static_cast<uint32_t>(p[1]) << 8 | static_cast<uint32_t>(p[2]) << 16 |
         static_cast<uint32_t>(p[3]) << 24;
}
uint16_t Le16(const uint8_t* p) { return static_cast<uint16_t>(p[0] | p[1] << 8); }

bool StartsWith(const uint8_t* data, size_t size, const char* magic, size_t n) {
  return size >= n && std::memcmp(data, magic, n) == 0;
}

bool Fail(std::string* error, const std::string& why) {
  *error = why;
  return false;
}

// PNG: signature, then the IHDR chunk (the specification requires it first): length 13, "IHDR",
// width and height (big-endian, 1..2^31-1).
bool PngHeader(const uint8_t* data, size_t size, ImageHeader* h, std::string* error) {
  if (size < 24) return Fail(error, "PNG header cut short (" + std::to_string(size) + " bytes)");
  if (Be32(data + 8) != 13 || std::memcmp(data + 12, "IHDR", 4) != 0) {
    return Fail(error, "PNG without an IHDR chunk first");
  }
  h->width = Be32(data + 16);
  h->height = Be32(data + 20);
  if (h->width == 0 || h->height == 0 || h->width > 0x7FFFFFFFu || h->height > 0x7FFFFFFFu)
    return Fail(error, "PNG of an impossible size " + std::to_string(h->width) + "x" + std::to_string(h->height));
  h->format = "PNG";
  return true;
}

// BMP: "BM", file header (14 bytes), then the DIB header whose size says its kind: 12 (OS/2 core:
// u16 width and height) or more (i32 width and height; a negative height is a top-down image).
bool BmpHeader(const uint8_t* data, size_t size, ImageHeader* h, std::string* error) {
  if (size < 26) return Fail(error, "BMP header cut short (" + std::to_string(size) + " bytes)");
  const uint32_t dib = Le32(data + 14);
  int64_t width = 0, height = 0;
  if (dib == 12) {
    width = Le16(data + 18);
    height = Le16(data + 20);
  } else if (dib >= 40 && size >= 26) {
    width = static_cast<int32_t>(Le32(data + 18));
    height = static_cast<int32_t>(Le32(data + 22));
  } else {
    return Fail(error, "BMP with an unknown header of " + std::to_string(dib) + " bytes");
  }
  height = height < 0 ? -height : height;
  if (width <= 0 || height <= 0) return Fail(error, "BMP of an impossible size");
  h->width = static_cast<uint64_t>(width);
  h->height = static_cast<uint64_t>(height);
  h->format = "BMP";
  return true;
}

// PNM (P1-P6): magic, then width and height as decimal numbers separated by whitespace, with
// comments from '#' to the end of a line.
bool PnmHeader(const uint8_t* data, size_t size, ImageHeader* h, std::string* error) {
  size_t at = 2;
  uint64_t value[2] = {0, 0};
  for (uint64_t& v : value) {
    for (;;) {  // whitespace and comments
      if (at >= size) return Fail(error, "PNM header cut short");
      if (data[at] == '#') {
        while (at < size && data[at] != '\n') ++at;
      } else if (std::isspace(data[at])) {
        ++at;
      } else {
        break;
      }
    }
    size_t digits = 0;
    for (; at < size && std::isdigit(data[at]); ++at, ++digits) {
      if (digits == 10) return Fail(error, "PNM of an impossible size");
      v = v * 10 + static_cast<uint64_t>(data[at] - '0');
    }
    if (digits == 0) return Fail(error, "PNM header without its width and height");
  }
  if (value[0] == 0 || value[1] == 0) return Fail(error, "PNM of zero size");
  h->width = value[0];
  h->height = value[1];
  h->format = "PNM";
  return true;
}

// JPEG: libjpeg reads the markers up to the first frame header (SOFn).
struct JpegErrors {
  jpeg_error_mgr manager;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
};

void JpegErrorExit(j_common_ptr info) {
  auto* errors = reinterpret_cast<JpegErrors*>(info->err);
  (*info->err->format_message)(info, errors->message);
  std::longjmp(errors->jump, 1);
}
void JpegSilent(j_common_ptr, int) {}

bool JpegHeader(const uint8_t* data, size_t size, ImageHeader* h, std::string* error) {
  jpeg_decompress_struct info;
  JpegErrors errors;
  info.err = jpeg_std_error(&errors.manager);
  errors.manager.error_exit = JpegErrorExit;
  errors.manager.emit_message = JpegSilent;
  errors.message[0] = '\0';
  // No object with a destructor lives between setjmp and a longjmp to it.
  if (setjmp(errors.jump) != 0) {
    jpeg_destroy_decompress(&info);
    return Fail(error, std::string("JPEG header unreadable: ") + errors.message);
  }
  jpeg_create_decompress(&info);
  jpeg_mem_src(&info, data, static_cast<unsigned long>(size));
  jpeg_read_header(&info, TRUE);
  h->width = info.image_width;
  h->height = info.image_height;
  jpeg_destroy_decompress(&info);
  h->format = "JPEG";
  return true;
}

// TIFF: libtiff over the bytes in memory, first directory only (what OpenCV decodes).
struct TiffMemory {
  const uint8_t* data;
  toff_t size;
  toff_t at;
};
tmsize_t TiffRead(thandle_t handle, void* out, tmsize_t n) {
  auto* m = static_cast<TiffMemory*>(handle);
  const toff_t left = m->at < m->size ? m->size - m->at : 0;
  const toff_t k = std::min<toff_t>(static_cast<toff_t>(n), left);
  std::memcpy(out, m->data + m->at, static_cast<size_t>(k));
  m->at += k;
  return static_cast<tmsize_t>(k);
}
tmsize_t TiffWrite(thandle_t, void*, tmsize_t) { return 0; }
toff_t TiffSeek(thandle_t handle, toff_t offset, int whence) {
  auto* m = static_cast<TiffMemory*>(handle);
  const toff_t base = whence == SEEK_SET ? 0 : whence == SEEK_CUR ? m->at : m->size;
  m->at = base + offset;
  return m->at;
}
int TiffClose(thandle_t) { return 0; }
toff_t TiffSize(thandle_t handle) { return static_cast<TiffMemory*>(handle)->size; }
int TiffNoMap(thandle_t, void**, toff_t*) { return 0; }
void TiffNoUnmap(thandle_t, void*, toff_t) {}
void TiffQuiet(const char*, const char*, va_list) {}

bool TiffHeader(const uint8_t* data, size_t size, ImageHeader* h, std::string* error) {
  // libtiff reports through process-wide handlers: silenced once (the reason is returned instead).
  static const bool quiet = [] {
    TIFFSetErrorHandler(TiffQuiet);
    TIFFSetWarningHandler(TiffQuiet);
    return true;
  }();
  (void)quiet;
  TiffMemory memory{data, static_cast<toff_t>(size), 0};
  TIFF* tiff = TIFFClientOpen("memory", "rm", &memory, TiffRead, TiffWrite, TiffSeek, TiffClose, TiffSize, TiffNoMap,
                              TiffNoUnmap);
  if (tiff == nullptr) return Fail(error, "TIFF header unreadable");
  uint32_t width = 0, height = 0;
  const bool ok = TIFFGetField(tiff, TIFFTAG_IMAGEWIDTH, &width) == 1 &&
                  TIFFGetField(tiff, TIFFTAG_IMAGELENGTH, &height) == 1;
  TIFFClose(tiff);
  if (!ok || width == 0 || height == 0) return Fail(error, "TIFF without a valid width and height");
  h->width = width;
  h->height = height;
  h->format = "TIFF";
  return true;
}

}  // namespace

bool ReadImageHeader(const uint8_t* data, size_t size, ImageHeader* header, std::string* error) {
  *header = ImageHeader{};
  if (size == 0) return Fail(error, "no data");
  if (StartsWith(data, size, "\xFF\xD8\xFF", 3)) return JpegHeader(data, size, header, error);
  if (StartsWith(data, size, "\x89PNG\r\n\x1A\n", 8)) return PngHeader(data, size, header, error);
  if (StartsWith(data, size, "BM", 2)) return BmpHeader(data, size, header, error);
  if (size >= 2 && data[0] == 'P' && data[1] >= '1' && data[1] <= '6') return PnmHeader(data, size, header, error);
  if (StartsWith(data, size, "II*\0", 4) || StartsWith(data, size, "MM\0*", 4)) {
    return TiffHeader(data, size, header, error);
  }
  return Fail(error, "not an image of a known format (JPEG, PNG, BMP, PNM, TIFF)");
}

}  // namespace vpr
