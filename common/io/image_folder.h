// Listing the images of a traverse folder in frame order.
#pragma once

#include <string>
#include <vector>

namespace vpr {

// Image files (.jpg .jpeg .png .bmp .ppm .pgm .tif .tiff, any case) directly in `dir`, sorted by file
// name. Throws when the folder does not exist or holds no image.
std::vector<std::string> ListImages(const std::string& dir);

}  // namespace vpr
