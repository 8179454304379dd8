#include "cli/eval_decisions.h"

#include <cmath>
#include <cstdio>
#include <limits>

#include "eval/decision_report.h"
#include "eval/open_set.h"
#include "eval/report.h"
#include "rerank/region_code.h"
#include "util/check.h"
#include "util/flag_checks.h"

namespace vpr::cli {

namespace {

bool HasSignatures(const DescriptorSet& set) { return !set.signatures.empty(); }

// "0.8:1.25:0.05": the speeds of `o` as --sequence-speeds writes them.
std::string SpeedRangeText(const SequenceOptions& o) {
  char text[64];
  std::snprintf(text, sizeof text, "%g:%g:%g", o.min_speed, o.max_speed, o.speed_step);
  return text;
}

// --sequence-speeds: parsed while the command line is (ParseSpeedRange names the part that is wrong).
CLI::Validator SpeedRange() {
  return CLI::Validator(
      [](std::string& value) -> std::string {
        SequenceOptions o;
        try {
          ParseSpeedRange(value, &o);
          o.Check();
        } catch (const Error& e) {
          return e.what();
        }
        return "";
      },
      "", "speed range");
}

}  // namespace

void DecisionSettings::Bind(CLI::App& app) {
  const std::string group = "Decisions (summary table, decisions.csv, pr_curves.csv, queries.csv)";
  rerank_flag =
      app.add_option("--rerank", rerank,
                     "re-score the K best by cosine by spatial verification of region signatures (0 = off; needs "
                     "descriptor files from this version's vpr encode)")
          ->type_name("K")
          ->check(InRange(0, 100000))
          ->group(group);
  app.add_option("--rerank-tolerance", rerank_tolerance,
                 "cells an inlier's box displacement may differ from the consensus")
      ->type_name("T")
      ->group(group);
  app.add_option("--rerank-weight", rerank_weight, "re-ranked score = cosine + W * inliers / query regions")
      ->type_name("W")
      ->group(group);
  app.add_option("--margin-window", margin_window,
                 "margin runner-up: best reference farther than W frames from the best")
      ->type_name("W")
      ->check(InRange(0, 1000000))
      ->group(group);
  app.add_option("--sequence", sequence, "also match sequences of the last L queries (0 = off)")
      ->type_name("L")
      ->check(InRange(0, 100000))
      ->group(group);
  app.add_option("--sequence-speeds", sequence_speeds,
                 "relative speeds of the sequence lines (reference frames per query frame): MIN:MAX or MIN:MAX:STEP")
      ->type_name("SPEEDS")
      ->default_str(SpeedRangeText(SequenceOptions{}))
      ->check(SpeedRange())
      ->group(group);
  app.add_option("--sequence-max-gap", sequence_max_gap, "a query frame jump above G restarts the sequence")
      ->type_name("G")
      ->check(InRange(1, 1000000000))
      ->group(group);
  app.add_option("--precision", precision, "report each decision's threshold and recall at precision >= P")
      ->type_name("P")
      ->group(group);
  open_set_flag =
      app.add_option("--open-set", open_set_range,
                     "also evaluate with references A..B-1 left out (RANGE = A:B, as --open-set=A:B or --open-set "
                     "A:B; bare: the second half) and count the queries of the left-out places declared known at the "
                     "threshold")
          ->type_name("[RANGE]")
          ->expected(0, 1)
          ->default_str("")
          ->group(group);
}

bool DecisionSettings::RerankGiven() const { return rerank_flag != nullptr && rerank_flag->count() > 0; }

bool DecisionSettings::OpenSet() const {
  return open_set_flag != nullptr && open_set_flag->count() > 0 && open_set_range != "false";
}

void DecisionSettings::Check() const {
  VPR_CHECK(std::isfinite(rerank_tolerance) && rerank_tolerance >= 0.f, "--rerank-tolerance must be >= 0 cells, got ",
            rerank_tolerance);
  VPR_CHECK(std::isfinite(rerank_weight) && rerank_weight >= 0.f, "--rerank-weight must be >= 0, got ", rerank_weight);
  VPR_CHECK(std::isfinite(precision) && precision >= 0.0 && precision <= 1.0, "--precision must be in [0, 1], got ",
            precision);
  // The syntax of A:B now; whether B fits the references once they are read.
  if (OpenSet()) ParseOpenSetRange(open_set_range, std::numeric_limits<int>::max());
}

DecisionRun DecisionRunOf(const DecisionSettings& settings, const DescriptorSet& queries,
                          const std::string& queries_path, const DescriptorSet& references,
                          const std::string& references_path) {
  DecisionRun run;
  SingleImageOptions& s = run.options.single;
  s.rerank = settings.rerank > 0;
  if (settings.rerank > 0) s.candidates = settings.rerank;
  s.tolerance = settings.rerank_tolerance;
  s.weight = settings.rerank_weight;
  s.margin.window = settings.margin_window;
  SequenceOptions& q = run.options.sequence_options;
  run.options.sequence = settings.sequence > 0;
  if (settings.sequence > 0) q.length = settings.sequence;
  if (!settings.sequence_speeds.empty()) ParseSpeedRange(settings.sequence_speeds, &q);
  q.max_frame_gap = settings.sequence_max_gap;
  q.margin_window = s.margin.window;
  run.precision = settings.precision;
  run.open_set = settings.OpenSet();
  if (run.open_set && settings.open_set_range != "true") run.open_set_range = settings.open_set_range;
  run.options.Check();

  if (s.rerank) {
    for (const auto& [set, path] : {std::pair<const DescriptorSet*, const std::string*>{&queries, &queries_path},
                                    {&references, &references_path}}) {
      if (HasSignatures(*set) && set->region_code == kRegionCodeName) continue;
      const std::string why = HasSignatures(*set)
                                  ? "'" + *path + "' holds region signatures of code '" + set->region_code +
                                        "', this build compares '" + kRegionCodeName + "'"
                                  : "'" + *path + "' holds no region signatures (made before they existed?)";
      VPR_CHECK(!settings.RerankGiven(), "--rerank: ", why, "; re-encode it with vpr encode");
      s.rerank = false;
      run.note = "re-ranking unavailable: " + why + "; re-encode with vpr encode to re-rank";
      break;
    }
  }
  return run;
}

namespace {

void WriteQueriesCsv(const std::string& path, const std::vector<DecisionSamples>& samples,
                     const std::vector<QueryDecision>& decisions, const DescriptorSet& queries,
                     const DescriptorSet& references, const GroundTruth& gt) {
  std::ofstream out = OpenReportFile(path);
  out << "query,query_image";
  for (const DecisionSamples& s : samples) out << ',' << s.name << "_reference," << s.name << "_value," << s.name << "_correct";
  out << ",inliers,sequence_length\n";
  for (size_t q = 0; q < decisions.size(); ++q) {
    out << q << ',' << queries.names[q];
    for (const DecisionSamples& s : samples) {
      const int r = s.rankings[q].front();
      out << ',' << references.names[r] << ',' << s.values[q] << ',' << (gt.IsCorrect(static_cast<int>(q), r) ? 1 : 0);
    }
    out << ',' << decisions[q].single.candidates.front().inliers << ',' << decisions[q].sequence.length << '\n';
  }
  VPR_CHECK(out.good(), "error writing '", path, "'");
}

}  // namespace

std::string RunDecisions(const DecisionRun& run, const DescriptorSet& queries, const DescriptorSet& references,
                         const GroundTruth& gt, const std::string& out_dir, const EvalMontage& montage) {
  const int nr = static_cast<int>(references.descriptors.size());
  const std::vector<RegionSignature> none;
  const bool rerank = run.options.single.rerank;
  const std::vector<RegionSignature>& qs = rerank ? queries.signatures : none;
  const std::vector<RegionSignature>& rs = rerank ? references.signatures : none;
  const std::vector<QueryDecision> decisions =
      DecideTraverse(queries.descriptors, qs, references.descriptors, rs, {}, run.options);
  const std::vector<DecisionSamples> samples = DecisionSamplesOf(decisions, run.options);
  std::vector<DecisionMetrics> metrics;
  for (const DecisionSamples& s : samples) metrics.push_back(EvaluateDecision(s, gt, run.precision));

  std::vector<OpenSetCounts> open;
  std::string open_note;
  if (run.open_set) {
    const OpenSetRange range = ParseOpenSetRange(run.open_set_range, nr);
    const std::vector<bool> kept = KeptReferences(range, nr);
    const std::vector<QueryDecision> open_decisions =
        DecideTraverse(queries.descriptors, qs, references.descriptors, rs, kept, run.options);
    open = CountOpenSet(DecisionSamplesOf(open_decisions, run.options), metrics, gt, kept);
    open_note = "open set: references " + std::to_string(range.first) + ".." + std::to_string(range.last - 1) +
                " left out; thresholds from the closed set above\n";
  }
  const std::string dir = out_dir + "/";
  WriteDecisionsCsv(dir + "decisions.csv", metrics, run.open_set ? &open : nullptr);
  WritePrCurvesCsv(dir + "pr_curves.csv", metrics);
  WritePrCurvesPng(dir + "pr_curve.png", metrics, "Region-VLAD decisions");
  WriteQueriesCsv(dir + "queries.csv", samples, decisions, queries, references, gt);
  if (montage.count > 0) WriteEvalMontage(montage, run.options, samples, decisions, queries, references, gt, out_dir);

  char settings[512];
  std::snprintf(settings, sizeof settings,
                "decisions: list of %d by cosine, re-ranking %s (tolerance %g cells, weight %g), margin window %d, "
                "sequence %s\n",
                run.options.single.candidates, rerank ? "on" : "off", run.options.single.tolerance,
                run.options.single.weight, run.options.single.margin.window,
                run.options.sequence ? ("L=" + std::to_string(run.options.sequence_options.length) + ", speeds " +
                                        std::to_string(run.options.sequence_options.min_speed).substr(0, 4) + ".." +
                                        std::to_string(run.options.sequence_options.max_speed).substr(0, 4))
                                           .c_str()
                                     : "off");
  std::string text = settings;
  if (!run.note.empty()) text += run.note + "\n";
  text += open_note;
  text += DecisionTable(metrics, run.open_set ? &open : nullptr);
  return text;
}

}  // namespace vpr::cli
