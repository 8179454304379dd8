#include "cli/eval_decisions.h"

#include <cmath>
#include <cstdio>

#include "eval/decision_report.h"
#include "eval/open_set.h"
#include "eval/report.h"
#include "rerank/region_code.h"
#include "util/check.h"

namespace vpr::cli {

const char* const kDecisionFlags[] = {"rerank",           "rerank-tolerance", "rerank-weight", "margin-window",
                                      "sequence",         "sequence-speeds",  "precision",     "open-set",
                                      "sequence-max-gap", nullptr};

const char* kDecisionFlagsHelp =
    "  --rerank K          re-score the K best by cosine by spatial verification of region signatures\n"
    "                      (default 10; 0 = off; needs descriptor files from this version's vpr encode)\n"
    "  --rerank-tolerance T  cells an inlier's box displacement may differ from the consensus (default 2)\n"
    "  --rerank-weight W   re-ranked score = cosine + W * inliers / query regions (default 1)\n"
    "  --margin-window W   margin runner-up: best reference farther than W frames from the best (default 3)\n"
    "  --sequence L        also match sequences of the last L queries (default 0 = off)\n"
    "  --sequence-speeds MIN:MAX[:STEP]  relative speeds of the sequence lines (default 0.8:1.25:0.05)\n"
    "  --sequence-max-gap G  a query frame jump above G restarts the sequence (default 5)\n"
    "  --precision P       report each decision's threshold and recall at precision >= P (default 0.99)\n"
    "  --open-set[=A:B]    also evaluate with references A..B-1 left out (default: the second half) and\n"
    "                      count the queries of the left-out places declared known at the threshold\n";

namespace {

bool HasSignatures(const DescriptorSet& set) { return !set.signatures.empty(); }

}  // namespace

DecisionRun DecisionRunFromFlags(const Flags& flags, const DescriptorSet& queries, const std::string& queries_path,
                                 const DescriptorSet& references, const std::string& references_path) {
  DecisionRun run;
  SingleImageOptions& s = run.options.single;
  const int k = flags.Int("rerank", s.candidates);
  VPR_CHECK(k >= 0, "--rerank must be >= 0 (0 = off), got ", k);
  s.rerank = k > 0;
  if (k > 0) s.candidates = k;
  s.tolerance = static_cast<float>(flags.Double("rerank-tolerance", s.tolerance));
  s.weight = static_cast<float>(flags.Double("rerank-weight", s.weight));
  s.margin.window = flags.Int("margin-window", s.margin.window);
  SequenceOptions& q = run.options.sequence_options;
  const int length = flags.Int("sequence", 0);
  VPR_CHECK(length >= 0, "--sequence must be >= 0 (0 = off), got ", length);
  run.options.sequence = length > 0;
  if (length > 0) q.length = length;
  if (flags.Has("sequence-speeds")) {
    try {
      ParseSpeedRange(flags.String("sequence-speeds", ""), &q);
    } catch (const Error& e) {
      Fail("--sequence-speeds: ", e.what());
    }
  }
  q.max_frame_gap = flags.Int("sequence-max-gap", static_cast<int>(q.max_frame_gap));
  q.margin_window = s.margin.window;
  run.precision = flags.Double("precision", run.precision);
  VPR_CHECK(std::isfinite(run.precision) && run.precision >= 0.0 && run.precision <= 1.0,
            "--precision must be in [0, 1], got ", run.precision);
  run.open_set = flags.Has("open-set");
  if (run.open_set && flags.String("open-set", "") != "true") run.open_set_range = flags.String("open-set", "");
  VPR_CHECK(std::isfinite(s.tolerance) && s.tolerance >= 0.f, "--rerank-tolerance must be >= 0 cells, got ", s.tolerance);
  VPR_CHECK(std::isfinite(s.weight) && s.weight >= 0.f, "--rerank-weight must be >= 0, got ", s.weight);
  VPR_CHECK(s.margin.window >= 0, "--margin-window must be >= 0 frames, got ", s.margin.window);
  VPR_CHECK(q.max_frame_gap >= 1, "--sequence-max-gap must be >= 1 frames, got ", q.max_frame_gap);
  run.options.Check();  // the rest (speeds) names the setting

  if (s.rerank) {
    for (const auto& [set, path] : {std::pair<const DescriptorSet*, const std::string*>{&queries, &queries_path},
                                    {&references, &references_path}}) {
      if (HasSignatures(*set) && set->region_code == kRegionCodeName) continue;
      const std::string why = HasSignatures(*set)
                                  ? "'" + *path + "' holds region signatures of code '" + set->region_code +
                                        "', this build compares '" + kRegionCodeName + "'"
                                  : "'" + *path + "' holds no region signatures (made before they existed?)";
      VPR_CHECK(!flags.Has("rerank"), "--rerank: ", why, "; re-encode it with vpr encode");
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
