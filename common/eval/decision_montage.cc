#include "eval/decision_montage.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "util/check.h"

namespace vpr {

namespace {

// Layout, in pixels.
constexpr int kImageWidth = 400;    // each image is scaled to this width
constexpr int kGap = 6;             // between the query and its reference
constexpr int kHeading = 46;        // the two text lines above a pair
constexpr int kPairSpacing = 14;    // between pairs of a column
constexpr int kColumnSpacing = 28;  // between columns
constexpr int kMarginPx = 18;
constexpr int kTitle = 44;
constexpr int kSectionTitle = 34;

const cv::Scalar kBackground(250, 248, 245);
const cv::Scalar kInk(40, 40, 40);
const cv::Scalar kCorrect(70, 150, 60);   // BGR green
const cv::Scalar kWrong(60, 60, 200);     // BGR red
const cv::Scalar kUnknown(120, 120, 120);
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

// A bright colour per inlier, spread around the hue circle (golden-angle steps).
cv::Scalar InlierColour(size_t i) {
  const int hue = static_cast<int>(std::fmod(static_cast<double>(i) * 137.508, 180.0));  // OpenCV hue: 0..179
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(hue, 200, 255)), bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  const cv::Vec3b c = bgr.at<cv::Vec3b>(0, 0);
  return cv::Scalar(c[0], c[1], c[2]);
}

cv::Mat ToBgr(const cv::Mat& image, const char* what) {
  VPR_CHECK(!image.empty() && image.depth() == CV_8U, "montage: the ", what, " image is empty or not 8-bit");
  cv::Mat bgr;
  if (image.channels() == 1)
    cv::cvtColor(image, bgr, cv::COLOR_GRAY2BGR);
  else if (image.channels() == 4)
    cv::cvtColor(image, bgr, cv::COLOR_BGRA2BGR);
  else
    bgr = image;
  return bgr;
}

int ScaledHeight(const cv::Mat& image) {
  return std::max(1, static_cast<int>(std::lround(static_cast<double>(image.rows) * kImageWidth / image.cols)));
}

int PairHeight(const MontagePair& p) {
  return kHeading + std::max(ScaledHeight(p.query_image), ScaledHeight(p.reference_image));
}

void Text(cv::Mat& canvas, const std::string& text, cv::Point at, double scale, const cv::Scalar& colour, int thickness) {
  cv::putText(canvas, text, at, kFont, scale, colour, thickness, cv::LINE_AA);
}

// Text shortened with "..." to fit `width` pixels.
std::string Fit(const std::string& text, double scale, int thickness, int width) {
  int baseline = 0;
  if (cv::getTextSize(text, kFont, scale, thickness, &baseline).width <= width) return text;
  std::string t = text;
  while (!t.empty() && cv::getTextSize(t + "...", kFont, scale, thickness, &baseline).width > width) t.pop_back();
  return t + "...";
}

cv::Rect2f BoxOf(const RegionSignature& s, int i, const CellGeometry& g, cv::Size original, double scale,
                 cv::Point2f offset) {
  VPR_CHECK(i >= 0 && i < s.count, "montage: region ", i, " of a signature of ", s.count);
  const uint8_t* b = &s.boxes[static_cast<size_t>(i) * 4];
  const cv::Rect2f r = g.ImageBox(b[0], b[1], b[2], b[3], original);
  return cv::Rect2f(offset.x + static_cast<float>(r.x * scale), offset.y + static_cast<float>(r.y * scale),
                    static_cast<float>(r.width * scale), static_cast<float>(r.height * scale));
}

void DrawPair(cv::Mat& canvas, const MontagePair& p, cv::Point origin, const CellGeometry& g) {
  const cv::Mat query = ToBgr(p.query_image, "query"), reference = ToBgr(p.reference_image, "reference");
  const int width = 2 * kImageWidth + kGap;
  // Heading: a band in the verdict's colour with the two lines in white.
  const cv::Scalar band = p.verdict > 0 ? kCorrect : p.verdict < 0 ? kWrong : kUnknown;
  cv::rectangle(canvas, cv::Rect(origin.x, origin.y, width, kHeading - 4), band, cv::FILLED);
  Text(canvas, Fit(p.heading, 0.52, 1, width - 16), origin + cv::Point(8, 18), 0.52, cv::Scalar(255, 255, 255), 1);
  Text(canvas, Fit(p.scores, 0.48, 1, width - 16), origin + cv::Point(8, 36), 0.48, cv::Scalar(255, 255, 255), 1);
  const cv::Point2f top(static_cast<float>(origin.x), static_cast<float>(origin.y + kHeading));
  const cv::Point2f query_at = top, reference_at = top + cv::Point2f(kImageWidth + kGap, 0);
  const double qs = static_cast<double>(kImageWidth) / query.cols, rs = static_cast<double>(kImageWidth) / reference.cols;
  cv::Mat scaled;
  cv::resize(query, scaled, cv::Size(kImageWidth, ScaledHeight(query)), 0, 0, cv::INTER_AREA);
  scaled.copyTo(canvas(cv::Rect(cv::Point(query_at), scaled.size())));
  cv::resize(reference, scaled, cv::Size(kImageWidth, ScaledHeight(reference)), 0, 0, cv::INTER_AREA);
  scaled.copyTo(canvas(cv::Rect(cv::Point(reference_at), scaled.size())));
  // Each inlier: its two boxes lightly filled, a line joining their centres, then the outlines, so
  // the images still show through and every match reads in its own colour.
  const cv::Rect area(origin.x, origin.y + kHeading, width, PairHeight(p) - kHeading);
  std::vector<std::pair<cv::Rect2f, cv::Rect2f>> boxes;
  for (const RegionPair& m : p.inliers)
    boxes.emplace_back(BoxOf(p.query_regions, m.query, g, query.size(), qs, query_at),
                       BoxOf(p.reference_regions, m.reference, g, reference.size(), rs, reference_at));
  auto blend = [&](const cv::Mat& overlay, double alpha) {
    cv::Mat target = canvas(area);
    cv::addWeighted(overlay(area), alpha, target, 1.0 - alpha, 0.0, target);
  };
  cv::Mat overlay = canvas.clone();
  for (size_t m = 0; m < boxes.size(); ++m) {
    cv::rectangle(overlay, cv::Rect(boxes[m].first), InlierColour(m), cv::FILLED);
    cv::rectangle(overlay, cv::Rect(boxes[m].second), InlierColour(m), cv::FILLED);
  }
  blend(overlay, 0.15);
  canvas.copyTo(overlay);
  for (size_t m = 0; m < boxes.size(); ++m) {
    const cv::Point2f a = (boxes[m].first.tl() + boxes[m].first.br()) * 0.5f;
    const cv::Point2f b = (boxes[m].second.tl() + boxes[m].second.br()) * 0.5f;
    cv::line(overlay, a, b, InlierColour(m), 1, cv::LINE_AA);
  }
  blend(overlay, 0.7);
  for (size_t m = 0; m < boxes.size(); ++m) {
    cv::rectangle(canvas, cv::Rect(boxes[m].first), InlierColour(m), 1, cv::LINE_AA);
    cv::rectangle(canvas, cv::Rect(boxes[m].second), InlierColour(m), 1, cv::LINE_AA);
    cv::circle(canvas, (boxes[m].first.tl() + boxes[m].first.br()) * 0.5f, 2, InlierColour(m), cv::FILLED, cv::LINE_AA);
    cv::circle(canvas, (boxes[m].second.tl() + boxes[m].second.br()) * 0.5f, 2, InlierColour(m), cv::FILLED,
               cv::LINE_AA);
  }
}

}  // namespace

void CellGeometry::Check() const {
  VPR_CHECK(map_rows > 0 && map_cols > 0 && input_width > 0 && input_height > 0, "montage: feature maps of ", map_rows,
            " x ", map_cols, " cells over an input of ", input_width, " x ", input_height, " pixels");
}

cv::Rect2f CellGeometry::ImageBox(int r0, int r1, int c0, int c1, cv::Size size) const {
  // Cells -> input pixels.
  const double cy = static_cast<double>(input_height) / map_rows, cx = static_cast<double>(input_width) / map_cols;
  double x0 = c0 * cx, x1 = c1 * cx, y0 = r0 * cy, y1 = r1 * cy;
  // Input pixels -> image pixels.
  if (resize == ResizeMode::kPlain) {
    const double sx = static_cast<double>(size.width) / input_width, sy = static_cast<double>(size.height) / input_height;
    x0 *= sx, x1 *= sx, y0 *= sy, y1 *= sy;
  } else {
    // The image was scaled by s so that it covers the input, then centre-cropped (cnn/feature_network.cc).
    const double s = std::max(static_cast<double>(input_width) / size.width, static_cast<double>(input_height) / size.height);
    const double ox = (size.width * s - input_width) / 2, oy = (size.height * s - input_height) / 2;
    x0 = (x0 + ox) / s, x1 = (x1 + ox) / s, y0 = (y0 + oy) / s, y1 = (y1 + oy) / s;
  }
  return cv::Rect2f(static_cast<float>(x0), static_cast<float>(y0), static_cast<float>(x1 - x0),
                    static_cast<float>(y1 - y0));
}

cv::Mat DrawMontage(const std::string& title, const std::vector<MontageSection>& sections,
                    const CellGeometry& geometry) {
  geometry.Check();
  VPR_CHECK(!sections.empty(), "montage: nothing to draw");
  const int column = 2 * kImageWidth + kGap;
  int height = 0;
  for (const MontageSection& s : sections) {
    int h = kSectionTitle;
    for (const MontagePair& p : s.pairs) {
      ToBgr(p.query_image, "query");
      ToBgr(p.reference_image, "reference");
      h += PairHeight(p) + kPairSpacing;
    }
    height = std::max(height, h);
  }
  const int n = static_cast<int>(sections.size());
  cv::Mat canvas(2 * kMarginPx + kTitle + height, 2 * kMarginPx + n * column + (n - 1) * kColumnSpacing, CV_8UC3,
                 kBackground);
  Text(canvas, Fit(title, 0.8, 2, canvas.cols - 2 * kMarginPx), cv::Point(kMarginPx, kMarginPx + 26), 0.8, kInk, 2);
  for (int i = 0; i < n; ++i) {
    cv::Point at(kMarginPx + i * (column + kColumnSpacing), kMarginPx + kTitle);
    Text(canvas, Fit(sections[i].title, 0.65, 2, column), at + cv::Point(0, 22), 0.65, kInk, 2);
    cv::line(canvas, at + cv::Point(0, 28), at + cv::Point(column, 28), kInk, 1, cv::LINE_AA);
    at.y += kSectionTitle;
    for (const MontagePair& p : sections[i].pairs) {
      DrawPair(canvas, p, at, geometry);
      at.y += PairHeight(p) + kPairSpacing;
    }
  }
  return canvas;
}

void WriteMontagePng(const std::string& path, const std::string& title, const std::vector<MontageSection>& sections,
                     const CellGeometry& geometry) {
  const cv::Mat image = DrawMontage(title, sections, geometry);
  bool ok = false;
  try {
    ok = cv::imwrite(path, image);
  } catch (const cv::Exception& e) {
    Fail("cannot write the montage '", path, "': ", e.what());
  }
  VPR_CHECK(ok, "cannot write the montage '", path, "' (does its folder exist?)");
}

}  // namespace vpr
