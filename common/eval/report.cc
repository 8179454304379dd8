#include "eval/report.h"

#include <cstdio>
#include <fstream>
#include <iomanip>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "util/check.h"

namespace vpr {

std::ofstream OpenReportFile(const std::string& path) {
  std::ofstream out(path);
  VPR_CHECK(out.good(), "cannot write '", path, "'");
  out << std::setprecision(9);
  return out;
}

void WriteMatchesCsv(const std::string& path, const EvaluationResult& result, const std::vector<std::string>& qn,
                     const std::vector<std::string>& rn) {
  std::ofstream out = OpenReportFile(path);
  out << "query,query_image,best_reference,reference_image,score,correct,first_correct_rank,top_k\n";
  for (size_t q = 0; q < result.queries.size(); ++q) {
    const QueryResult& r = result.queries[q];
    out << q << ',' << (q < qn.size() ? qn[q] : "") << ',' << r.top[0] << ','
        << (static_cast<size_t>(r.top[0]) < rn.size() ? rn[r.top[0]] : "") << ',' << r.top_scores[0] << ','
        << (r.best_correct ? 1 : 0) << ',' << r.first_correct_rank << ',';
    for (size_t i = 0; i < r.top.size(); ++i) out << (i ? " " : "") << r.top[i];
    out << '\n';
  }
  VPR_CHECK(out.good(), "error writing '", path, "'");
}

void WritePrCurveCsv(const std::string& path, const std::vector<PrPoint>& curve) {
  std::ofstream out = OpenReportFile(path);
  out << "threshold,precision,recall\n";
  for (const PrPoint& p : curve) out << p.threshold << ',' << p.precision << ',' << p.recall << '\n';
  VPR_CHECK(out.good(), "error writing '", path, "'");
}

void WritePrCurvePng(const std::string& path, const std::vector<PrPoint>& curve, const std::string& title) {
  WritePrCurvesPlot(path, {{"", &curve}}, title);
}

void WritePrCurvesPlot(const std::string& path, const std::vector<LabelledCurve>& curves, const std::string& title) {
  const int W = 640, H = 480, left = 70, right = 20, top = 50, bottom = 60;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  const int pw = W - left - right, ph = H - top - bottom;
  auto to_px = [&](double recall, double precision) {
    return cv::Point(left + static_cast<int>(recall * pw + 0.5), top + static_cast<int>((1.0 - precision) * ph + 0.5));
  };
  const cv::Scalar grid(225, 225, 225), axis(0, 0, 0);
  // Distinct colours (BGR), the first the single-curve plot's blue.
  const cv::Scalar colours[] = {{200, 80, 20}, {30, 30, 220}, {40, 160, 40}, {0, 140, 230}, {160, 40, 160},
                                {120, 120, 120}};
  for (int i = 0; i <= 10; ++i) {
    const double v = i / 10.0;
    cv::line(img, to_px(v, 0), to_px(v, 1), grid, 1);
    cv::line(img, to_px(0, v), to_px(1, v), grid, 1);
    char label[8];
    std::snprintf(label, sizeof label, "%.1f", v);
    if (i % 2 == 0) {
      cv::putText(img, label, to_px(v, 0) + cv::Point(-12, 20), cv::FONT_HERSHEY_SIMPLEX, 0.45, axis, 1, cv::LINE_AA);
      cv::putText(img, label, to_px(0, v) + cv::Point(-35, 5), cv::FONT_HERSHEY_SIMPLEX, 0.45, axis, 1, cv::LINE_AA);
    }
  }
  cv::rectangle(img, to_px(0, 1), to_px(1, 0), axis, 1);
  int legend_row = 0;
  for (size_t c = 0; c < curves.size(); ++c) {
    const std::vector<PrPoint>& curve = *curves[c].curve;
    const cv::Scalar& line = colours[c % (sizeof colours / sizeof colours[0])];
    for (size_t i = 1; i < curve.size(); ++i)
      cv::line(img, to_px(curve[i - 1].recall, curve[i - 1].precision), to_px(curve[i].recall, curve[i].precision),
               line, 2, cv::LINE_AA);
    if (curves[c].label.empty()) continue;
    // Legend in the lower left, where PR curves rarely pass.
    const cv::Point at = to_px(0, 0) + cv::Point(10, -12 - 18 * (static_cast<int>(curves.size()) - 1 - legend_row++));
    cv::line(img, at + cv::Point(0, -4), at + cv::Point(20, -4), line, 2, cv::LINE_AA);
    cv::putText(img, curves[c].label, at + cv::Point(26, 0), cv::FONT_HERSHEY_SIMPLEX, 0.42, axis, 1, cv::LINE_AA);
  }
  cv::putText(img, "recall", cv::Point(left + pw / 2 - 25, H - 15), cv::FONT_HERSHEY_SIMPLEX, 0.6, axis, 1, cv::LINE_AA);
  cv::putText(img, "precision", cv::Point(5, top - 15), cv::FONT_HERSHEY_SIMPLEX, 0.5, axis, 1, cv::LINE_AA);
  cv::putText(img, title, cv::Point(left + 60, 30), cv::FONT_HERSHEY_SIMPLEX, 0.6, axis, 1, cv::LINE_AA);
  bool ok = false;
  try {
    ok = cv::imwrite(path, img);
  } catch (const cv::Exception& e) {
    Fail("cannot write plot '", path, "': ", e.what());
  }
  VPR_CHECK(ok, "cannot write plot '", path, "'");
}

}  // namespace vpr
