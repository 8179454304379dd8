// The decision montage (common/eval/decision_montage.h): feature-map cells placed in the image by
// hand-computed geometry (plain resize and centre crop), the drawing's refusals, and a drawn pair
// whose inlier boxes land where the geometry says.
#include "eval/decision_montage.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "testing/hand_signature.h"
#include "testing/test_support.h"

namespace vpr {
namespace {

CellGeometry Geometry(ResizeMode mode) {
  CellGeometry g;
  g.map_rows = 13;
  g.map_cols = 13;
  g.input_width = 227;
  g.input_height = 227;
  g.resize = mode;
  return g;
}

TEST(CellGeometry, PlainResizeStretchesTheMapOverTheImage) {
  // A 960 x 540 image: a cell is 960/13 wide and 540/13 high.
  const cv::Rect2f box = Geometry(ResizeMode::kPlain).ImageBox(2, 4, 5, 7, cv::Size(960, 540));
  EXPECT_NEAR(box.x, 5 * 960.0 / 13, 1e-3);
  EXPECT_NEAR(box.width, 2 * 960.0 / 13, 1e-3);
  EXPECT_NEAR(box.y, 2 * 540.0 / 13, 1e-3);
  EXPECT_NEAR(box.height, 2 * 540.0 / 13, 1e-3);
}

TEST(CellGeometry, CentreCropCoversTheMiddle) {
  // 960 x 540 scaled by 227/540 to 403.5 x 227, then the middle 227 columns: the crop is the
  // image's columns 210 .. 750 (540 wide), all its rows. The whole map is that square.
  const CellGeometry g = Geometry(ResizeMode::kCenterCrop);
  const cv::Rect2f all = g.ImageBox(0, 13, 0, 13, cv::Size(960, 540));
  EXPECT_NEAR(all.x, 210.0, 1e-3);
  EXPECT_NEAR(all.width, 540.0, 1e-3);
  EXPECT_NEAR(all.y, 0.0, 1e-3);
  EXPECT_NEAR(all.height, 540.0, 1e-3);
  const cv::Rect2f cell = g.ImageBox(0, 1, 12, 13, cv::Size(960, 540));  // top right cell
  EXPECT_NEAR(cell.x, 210.0 + 12 * 540.0 / 13, 1e-3);
  EXPECT_NEAR(cell.width, 540.0 / 13, 1e-3);
  CellGeometry bad = g;
  bad.map_rows = 0;
  EXPECT_VPR_ERROR(bad.Check(), "0 x 13 cells");
}

MontagePair Pair() {
  MontagePair p;
  p.heading = "query 1 -> reference 2";
  p.scores = "margin 0.1";
  p.verdict = 1;
  p.query_image = cv::Mat(260, 400, CV_8UC3, cv::Scalar(128, 128, 128));  // drawn at its own size (400 wide)
  p.reference_image = cv::Mat(130, 200, CV_8UC1, cv::Scalar(128));       // scaled by 2
  p.query_regions = testing::HandQuery();
  p.reference_regions = testing::HandReference();
  p.inliers = {{3, 3}};  // q3 [9,10)x[9,12), r3 [8,10)x[9,10)
  return p;
}

TEST(DecisionMontage, DrawsTheInlierBoxesWhereTheGeometrySays) {
  const CellGeometry g = Geometry(ResizeMode::kPlain);
  const cv::Mat plain = DrawMontage("title", {{"section", {Pair()}}}, g);
  MontagePair none = Pair();
  none.inliers.clear();
  const cv::Mat empty = DrawMontage("title", {{"section", {none}}}, g);
  ASSERT_EQ(plain.size(), empty.size());
  // Find the query image (uniform grey) in the empty drawing, then look inside q3's box there.
  cv::Mat grey;
  cv::inRange(empty, cv::Scalar(128, 128, 128), cv::Scalar(128, 128, 128), grey);
  const cv::Rect image = cv::boundingRect(grey);
  ASSERT_GE(image.width, 400);  // the query and (scaled) reference side by side, with a gap
  const cv::Rect2f q3 = g.ImageBox(9, 10, 9, 12, cv::Size(400, 260));
  const cv::Point inside(image.x + static_cast<int>(q3.x + q3.width / 2), image.y + static_cast<int>(q3.y + 2));
  EXPECT_EQ(empty.at<cv::Vec3b>(inside), cv::Vec3b(128, 128, 128));
  EXPECT_NE(plain.at<cv::Vec3b>(inside), cv::Vec3b(128, 128, 128));  // tinted by the inlier's box
  // Far from every box (q3 and r3 sit low and right): untouched.
  const cv::Point far(image.x + 10, image.y + 10);
  EXPECT_EQ(plain.at<cv::Vec3b>(far), cv::Vec3b(128, 128, 128));
}

TEST(DecisionMontage, RefusesWhatItCannotDraw) {
  const CellGeometry g = Geometry(ResizeMode::kPlain);
  MontagePair p = Pair();
  p.inliers = {{7, 0}};
  EXPECT_VPR_ERROR(DrawMontage("t", {{"s", {p}}}, g), "region 7 of a signature of 6");
  p = Pair();
  p.reference_image = cv::Mat();
  EXPECT_VPR_ERROR(DrawMontage("t", {{"s", {p}}}, g), "reference image is empty");
  EXPECT_VPR_ERROR(DrawMontage("t", {}, g), "nothing to draw");
  EXPECT_VPR_ERROR(WriteMontagePng("/nonexistent-folder/m.png", "t", {{"s", {Pair()}}}, g), "/nonexistent-folder/m.png");
}

TEST(DecisionMontage, WritesAPngOfTheDrawing) {
  const testing::TempDir dir;
  const std::string path = dir.path() + "/m.png";
  const std::vector<MontageSection> sections = {{"most", {Pair(), Pair()}}, {"least", {Pair()}}};
  WriteMontagePng(path, "t", sections, Geometry(ResizeMode::kPlain));
  const cv::Mat read = cv::imread(path);
  EXPECT_EQ(read.size(), DrawMontage("t", sections, Geometry(ResizeMode::kPlain)).size());
}

}  // namespace
}  // namespace vpr
