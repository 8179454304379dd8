// Listing a traverse folder (common/io/image_folder.h).
#include "io/image_folder.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "testing/test_support.h"

namespace vpr {
namespace {

TEST(ImageFolder, ListsImagesSortedByName) {
  testing::TempDir dir;
  for (const char* name : {"Image010.jpg", "Image002.JPG", "a.png", "b.jpeg", "c.bmp", "d.ppm", "e.pgm", "f.tif",
                           "g.TIFF", "notes.txt", "image.jpg.bak", "noext"})
    dir.Write(name, "x");
  std::filesystem::create_directories(dir.File("sub.jpg"));  // a folder, even with an image name
  dir.Write("sub.jpg/inner.jpg", "x");
  const std::vector<std::string> got = ListImages(dir.path());
  std::vector<std::string> names;
  for (const auto& p : got) names.push_back(std::filesystem::path(p).filename().string());
  EXPECT_EQ(names, (std::vector<std::string>{"Image002.JPG", "Image010.jpg", "a.png", "b.jpeg", "c.bmp", "d.ppm",
                                             "e.pgm", "f.tif", "g.TIFF"}));
  EXPECT_EQ(std::filesystem::path(got[0]).parent_path(), std::filesystem::path(dir.path()));
}

TEST(ImageFolder, RejectsMissingOrEmptyFolder) {
  testing::TempDir dir;
  EXPECT_VPR_ERROR(ListImages(dir.File("absent")), "absent");
  dir.Write("readme.txt", "x");
  EXPECT_VPR_ERROR(ListImages(dir.path()), dir.path());
}

}  // namespace
}  // namespace vpr
