// The report of every decision variable `vpr eval` scored: a text table (printed and in
// summary.txt), decisions.csv, pr_curves.csv, and their PR curves drawn together.
#pragma once

#include <string>
#include <vector>

#include "eval/decision_metrics.h"
#include "eval/open_set.h"

namespace vpr {

// One line per decision: AUC-PR, R@1/5/10, R@100P, max F1, threshold and recall at the precision
// asked for. With `open_set` (may be null), the open-set counts after it.
std::string DecisionTable(const std::vector<DecisionMetrics>& metrics, const std::vector<OpenSetCounts>* open_set);

// decision,auc,recall_at_1,recall_at_5,recall_at_10,recall_at_100p,max_f1,precision,threshold,
// recall_at_threshold[,open_unknown,open_declared_known,open_known,open_known_accepted,
// open_known_accepted_correct]
void WriteDecisionsCsv(const std::string& path, const std::vector<DecisionMetrics>& metrics,
                       const std::vector<OpenSetCounts>* open_set);

// decision,threshold,precision,recall: every decision's curve.
void WritePrCurvesCsv(const std::string& path, const std::vector<DecisionMetrics>& metrics);

// A 640x480 plot with every decision's curve in its own colour, and a legend with their AUCs.
void WritePrCurvesPng(const std::string& path, const std::vector<DecisionMetrics>& metrics, const std::string& title);

}  // namespace vpr
