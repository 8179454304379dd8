#include "io/image_folder.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "util/check.h"

namespace vpr {

std::vector<std::string> ListImages(const std::string& dir) {
  namespace fs = std::filesystem;
  VPR_CHECK(fs::is_directory(dir), "image folder '", dir, "' does not exist or is not a folder");
  static const char* kExtensions[] = {".jpg", ".jpeg", ".png", ".bmp", ".ppm", ".pgm", ".tif", ".tiff"};
  std::vector<std::string> paths;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    std::string ext = entry.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (std::find(std::begin(kExtensions), std::end(kExtensions), ext) != std::end(kExtensions))
      paths.push_back(entry.path().string());
  }
  std::sort(paths.begin(), paths.end());
  VPR_CHECK(!paths.empty(), "image folder '", dir, "' holds no images (looked for .jpg .png .bmp .ppm .pgm .tif)");
  return paths;
}

}  // namespace vpr
