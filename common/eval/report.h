// Evaluation output files: per-query matches (CSV), the PR curve (CSV) and a PR-curve plot (PNG).
#pragma once

#include <fstream>
#include <string>
#include <vector>

#include "eval/evaluation.h"

namespace vpr {

// A report file opened for writing, floats at 9 significant digits; throws naming the path.
std::ofstream OpenReportFile(const std::string& path);

// query,query_image,best_reference,reference_image,score,correct,first_correct_rank,top_k (space-separated)
void WriteMatchesCsv(const std::string& path, const EvaluationResult& result, const std::vector<std::string>& query_names,
                     const std::vector<std::string>& reference_names);
// threshold,precision,recall
void WritePrCurveCsv(const std::string& path, const std::vector<PrPoint>& curve);
// A 640x480 plot of precision against recall with the AUC in its title.
void WritePrCurvePng(const std::string& path, const std::vector<PrPoint>& curve, const std::string& title);

// The same plot with several curves, each in its own colour and named in a legend (an empty label
// gets no legend entry).
struct LabelledCurve {
  std::string label;
  const std::vector<PrPoint>* curve = nullptr;
};
void WritePrCurvesPlot(const std::string& path, const std::vector<LabelledCurve>& curves, const std::string& title);

}  // namespace vpr
