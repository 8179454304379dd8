// A picture of decisions (issue 12, section 6): each query beside the reference it was matched to,
// with the inlier region matches of spatial re-ranking drawn (boxes and lines in one colour per
// match) and the scores printed above; groups of them side by side under a title (`vpr eval
// --montage N`: the N most and least confident decisions; `vpr query --montage FILE`: one query).
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "cnn/model_spec.h"
#include "rerank/region_signature.h"
#include "rerank/spatial_match.h"

namespace vpr {

// Where a feature-map cell lies in an image: the maps cover the network input evenly, and the input
// is the image resized (plain) or its centre crop (docs/model_specs.md).
struct CellGeometry {
  int map_rows = 0;     // H of the feature maps
  int map_cols = 0;     // W
  int input_width = 0;  // the network's input
  int input_height = 0;
  ResizeMode resize = ResizeMode::kPlain;
  void Check() const;
  // The image rectangle (in pixels of an image of `size`) of the box [r0, r1) x [c0, c1) in cells.
  cv::Rect2f ImageBox(int r0, int r1, int c0, int c1, cv::Size size) const;
};

struct MontagePair {
  std::string heading;   // first line, e.g. "query 12 Image012.jpg -> reference 10 Image010.jpg"
  std::string scores;    // second line, e.g. "margin 0.214  re-ranked 0.612  cosine 0.391  inliers 51/230"
  int verdict = 0;       // 1 correct, -1 wrong (the heading's colour), 0 unknown
  cv::Mat query_image;   // 8-bit BGR, any size
  cv::Mat reference_image;
  RegionSignature query_regions;      // boxes of the inliers' query regions
  RegionSignature reference_regions;  // and of their reference regions
  std::vector<RegionPair> inliers;    // drawn; indices into the two signatures
};

struct MontageSection {
  std::string title;  // above the column, e.g. "most confident (margin)"
  std::vector<MontagePair> pairs;
};

// The sections as columns side by side (query left, reference right in each pair), under `title`.
// Throws vpr::Error for an empty image or an inlier index outside its signature.
cv::Mat DrawMontage(const std::string& title, const std::vector<MontageSection>& sections,
                    const CellGeometry& geometry);
// DrawMontage into a PNG file; throws naming the file when it cannot be written.
void WriteMontagePng(const std::string& path, const std::string& title, const std::vector<MontageSection>& sections,
                     const CellGeometry& geometry);

}  // namespace vpr
