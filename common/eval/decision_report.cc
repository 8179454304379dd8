#include "eval/decision_report.h"

#include <cstdarg>
#include <cstdio>

#include "eval/report.h"
#include "util/check.h"

namespace vpr {

namespace {

std::string Format(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string Format(const char* format, ...) {
  char buffer[512];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buffer, sizeof buffer, format, args);
  va_end(args);
  return buffer;
}

}  // namespace

std::string DecisionTable(const std::vector<DecisionMetrics>& metrics, const std::vector<OpenSetCounts>* open_set) {
  VPR_CHECK(!metrics.empty(), "decision table: no decisions");
  std::string t = Format("%-16s %7s %6s %6s %6s %7s %6s %12s %8s\n", "decision", "AUC-PR", "R@1", "R@5", "R@10",
                         "R@100P", "maxF1", "threshold", "recall");
  for (const DecisionMetrics& m : metrics) {
    t += Format("%-16s %7.4f %6.3f %6.3f %6.3f %7.3f %6.3f %12.6g %8.3f\n", m.name.c_str(), m.auc, m.recall_at_1,
                m.recall_at_5, m.recall_at_10, m.recall_at_full_precision, m.max_f1, m.operating_point.threshold,
                m.operating_point.recall);
  }
  t += Format("(threshold, recall: the operating point at precision >= %g on this run; inf: not reachable)\n",
              metrics.front().precision);
  if (open_set != nullptr) {
    t += Format("\n%-16s %12s %9s %14s %7s %9s %8s\n", "open set", "threshold", "unknown", "declared known", "known",
                "accepted", "correct");
    for (const OpenSetCounts& c : *open_set) {
      t += Format("%-16s %12.6g %9d %14d %7d %9d %8d\n", c.name.c_str(), c.threshold, c.unknown_queries,
                  c.declared_known, c.known_queries, c.known_accepted, c.known_accepted_correct);
    }
  }
  return t;
}

void WriteDecisionsCsv(const std::string& path, const std::vector<DecisionMetrics>& metrics,
                       const std::vector<OpenSetCounts>* open_set) {
  std::ofstream out = OpenReportFile(path);
  out << "decision,auc,recall_at_1,recall_at_5,recall_at_10,recall_at_100p,max_f1,precision,threshold,"
         "recall_at_threshold";
  if (open_set) out << ",open_unknown,open_declared_known,open_known,open_known_accepted,open_known_accepted_correct";
  out << '\n';
  for (size_t i = 0; i < metrics.size(); ++i) {
    const DecisionMetrics& m = metrics[i];
    out << m.name << ',' << m.auc << ',' << m.recall_at_1 << ',' << m.recall_at_5 << ',' << m.recall_at_10 << ','
        << m.recall_at_full_precision << ',' << m.max_f1 << ',' << m.precision << ',' << m.operating_point.threshold
        << ',' << m.operating_point.recall;
    if (open_set) {
      const OpenSetCounts* c = nullptr;
      for (const OpenSetCounts& o : *open_set)
        if (o.name == m.name) c = &o;
      VPR_CHECK(c != nullptr, "decisions CSV: no open-set counts for '", m.name, "'");
      out << ',' << c->unknown_queries << ',' << c->declared_known << ',' << c->known_queries << ','
          << c->known_accepted << ',' << c->known_accepted_correct;
    }
    out << '\n';
  }
  VPR_CHECK(out.good(), "error writing '", path, "'");
}

void WritePrCurvesCsv(const std::string& path, const std::vector<DecisionMetrics>& metrics) {
  std::ofstream out = OpenReportFile(path);
  out << "decision,threshold,precision,recall\n";
  for (const DecisionMetrics& m : metrics)
    for (const PrPoint& p : m.curve) out << m.name << ',' << p.threshold << ',' << p.precision << ',' << p.recall << '\n';
  VPR_CHECK(out.good(), "error writing '", path, "'");
}

void WritePrCurvesPng(const std::string& path, const std::vector<DecisionMetrics>& metrics, const std::string& title) {
  std::vector<LabelledCurve> curves;
  for (const DecisionMetrics& m : metrics)
    curves.push_back({Format("%s  AUC %.3f  R@1 %.3f", m.name.c_str(), m.auc, m.recall_at_1), &m.curve});
  WritePrCurvesPlot(path, curves, title);
}

}  // namespace vpr
