#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include "cli/cli_support.h"
#include "cli/commands.h"
#include "cli/eval_decisions.h"
#include "eval/answer_decisions.h"
#include "eval/decision_report.h"
#include "eval/evaluation.h"
#include "eval/report.h"
#include "io/answers_csv.h"
#include "io/descriptor_file.h"
#include "io/image_folder.h"
#include "rerank/region_code.h"
#include "util/check.h"

namespace vpr::cli {

namespace {

// A traverse given as an image folder (encoded now) or as a descriptor file from `vpr encode`.
DescriptorSet LoadTraverse(const std::string& path, const Flags& flags, const std::string& label) {
  if (std::filesystem::is_regular_file(path)) {
    DescriptorSet set = ReadDescriptorSet(path);
    if (flags.Has("vocab")) {
      const LoadedVocabulary lv = LoadVocabularyAndModel(flags);
      VPR_CHECK(set.vocabulary_id == lv.vocabulary.id(), "descriptor file '", path, "' was made with vocabulary ",
                set.vocabulary_id, ", not ", lv.vocabulary.id());
    }
    return set;
  }
  const LoadedVocabulary lv = LoadVocabularyAndModel(flags);
  const VladOptions vlad = VladOptionsFromFlags(flags);
  const VocabularyInfo& info = lv.vocabulary.info();
  const PlaceEncoder encoder(lv.vocabulary, {info.top_n, info.step}, vlad);
  const std::vector<std::string> images = ListImages(path);
  DescriptorSet set;
  int zeros = 0;
  set.descriptors = EncodeImages(lv.spec, info.blob, images, encoder, TraverseOptionsFromFlags(flags, label), &zeros,
                                 &set.signatures);
  set.region_code = kRegionCodeName;
  if (zeros > 0) std::fprintf(stderr, "warning: %d %s images gave an all-zero descriptor\n", zeros, label.c_str());
  for (const auto& p : images) set.names.push_back(BaseName(p));
  set.vocabulary_id = lv.vocabulary.id();
  set.normalization = ToString(vlad.normalization);
  set.V = lv.vocabulary.V();
  set.K = lv.vocabulary.K();
  return set;
}

// Writes the PR curve files and the summary of `result` into out_dir, `decisions` (the decision
// table, which then also drew pr_curve.png) after the metrics; returns the summary text.
std::string WriteReport(const std::string& out_dir, const EvaluationResult& result, const std::string& header,
                        bool with_recall_at_5, const std::string& decisions = "") {
  std::filesystem::create_directories(out_dir);
  const std::string dir = out_dir + "/";
  WritePrCurveCsv(dir + "pr_curve.csv", result.curve);
  if (decisions.empty()) {
    char title[128];
    std::snprintf(title, sizeof title, "Region-VLAD  AUC-PR %.4f  R@1 %.3f", result.auc, result.recall_at_1);
    WritePrCurvePng(dir + "pr_curve.png", result.curve, title);
  }
  char metrics[256];
  if (with_recall_at_5) {
    std::snprintf(metrics, sizeof metrics, "AUC-PR %.4f\nRecall@1 %.4f\nRecall@5 %.4f\nRecall@10 %.4f\n", result.auc,
                  result.recall_at_1, result.recall_at_5, result.recall_at_10);
  } else {
    std::snprintf(metrics, sizeof metrics, "AUC-PR %.4f\nRecall@1 %.4f\n", result.auc, result.recall_at_1);
  }
  const std::string summary = header + "\n" + metrics + (decisions.empty() ? "" : "\n" + decisions);
  FILE* f = std::fopen((dir + "summary.txt").c_str(), "w");
  VPR_CHECK(f != nullptr, "cannot write '", dir, "summary.txt'");
  std::fputs(summary.c_str(), f);
  std::fclose(f);
  return summary;
}

// --answers: the answers a running matcher gave (vpr-extractor --answers-csv). The query index is
// its frame number, the reference index the matched frame. The first table scores each query's best
// match by cosine (as the offline one above scores the cosines); the decision table every decision
// variable the answers carry (eval/answer_decisions.h).
int EvalAnswers(const Flags& flags) {
  const std::string path = flags.Required("answers");
  std::vector<AnswerRecord> rows = ReadAnswersCsv(path);
  VPR_CHECK(!rows.empty(), "answers file '", path, "' holds no query");
  std::sort(rows.begin(), rows.end(), [](const AnswerRecord& a, const AnswerRecord& b) { return a.frame < b.frame; });
  std::vector<QueryResult> rankings(rows.size());
  int64_t max_ref = 0;
  for (size_t i = 0; i < rows.size(); ++i) {
    const AnswerRecord& r = rows[i];
    VPR_CHECK(r.frame == static_cast<int64_t>(i), "answers file '", path, "': query frames must be 0..", rows.size() - 1,
              " once each (found frame ", r.frame, " at position ", i, ")");
    VPR_CHECK(!r.matches.empty(), "answers file '", path, "': query frame ", r.frame, " has no match (",
              r.error.empty() ? "no answer" : r.error, ")");
    const AnswerMatchRecord* best = &r.matches.front();
    for (const AnswerMatchRecord& m : r.matches) {
      if (m.cosine > best->cosine || (m.cosine == best->cosine && m.frame < best->frame)) best = &m;
      max_ref = std::max(max_ref, m.frame);
    }
    rankings[i].top = {static_cast<int>(best->frame)};
    rankings[i].top_scores = {best->cosine};
    if (r.sequence_valid) max_ref = std::max(max_ref, r.sequence_reference_frame);
  }
  const int nq = static_cast<int>(rows.size()), nr = static_cast<int>(max_ref + 1);
  const GroundTruth gt = flags.Has("tolerance") ? GroundTruth::FromTolerance(nq, nr, flags.Int("tolerance", 0))
                                                : GroundTruth::FromFile(flags.String("ground-truth", ""), nq, nr);
  const EvaluationResult result = EvaluateRankings(std::move(rankings), gt);
  if (!flags.Has("quiet")) {
    for (int q = 0; q < nq; ++q)
      std::printf("query %3d -> reference frame %3d cosine %.4f %s\n", q, result.queries[q].top[0],
                  result.queries[q].top_scores[0], result.queries[q].best_correct ? "correct" : "wrong");
  }
  const double precision = flags.Double("precision", 0.99);
  VPR_CHECK(std::isfinite(precision) && precision >= 0.0 && precision <= 1.0, "--precision must be in [0, 1], got ",
            precision);
  std::vector<DecisionMetrics> metrics;
  for (const DecisionSamples& s : AnswerDecisionSamples(rows, path))
    metrics.push_back(EvaluateDecision(s, gt, precision));
  const std::string out_dir = flags.Required("out");
  std::filesystem::create_directories(out_dir);
  WriteDecisionsCsv(out_dir + "/decisions.csv", metrics, nullptr);
  WritePrCurvesCsv(out_dir + "/pr_curves.csv", metrics);
  WritePrCurvesPng(out_dir + "/pr_curve.png", metrics, "Region-VLAD decisions (services)");
  std::string decisions = "decisions: from the matcher's answers (decided on " + rows.front().decided_on + ")\n";
  decisions += DecisionTable(metrics, nullptr);
  std::printf("%s", WriteReport(out_dir, result,
                                "queries " + std::to_string(nq) + " answered by the matcher (" + path +
                                    "), ground truth " + gt.description(),
                                false, decisions)
                        .c_str());
  return 0;
}

}  // namespace

int RunEval(int argc, char** argv) {
  const Flags flags(argc, argv, 1, {"help", "quiet", "open-set"});
  if (flags.Has("help")) {
    std::printf("usage: vpr eval --queries DIR|FILE --references DIR|FILE (--tolerance T | --ground-truth FILE)\n"
                "                --out DIR [--vocab FILE] [flags]\n"
                "  Matches every query against every reference by VLAD dot product.\n"
                "  --queries, --references  image folders (encoded with --vocab) or descriptor files (vpr encode)\n"
                "  --tolerance T       reference r is correct for query i when |r - i| <= T\n"
                "  --ground-truth FILE lines 'QUERY REF [REF ...]' (0-based indices)\n"
                "  --out DIR           writes matches.csv, pr_curve.csv, pr_curve.png, summary.txt\n"
                "  --top-k K           references kept per query (default 10)\n"
                "  --answers FILE      instead of --queries/--references: score the answers a running matcher\n"
                "                      gave (vpr-extractor --answers-csv); query i = frame i\n"
                "  --quiet             no per-query lines\n"
                "  The summary's first lines (AUC-PR, Recall@k) are the cosine ranking's; a table of every\n"
                "  decision variable follows (also decisions.csv, pr_curves.csv, queries.csv; pr_curve.png\n"
                "  draws them together):\n%s%s%s",
                kDecisionFlagsHelp, kMontageFlagsHelp, kEncoderFlagsHelp);
    return 0;
  }
  std::set<std::string> known = {"help", "quiet", "vocab", "model", "norm", "power", "threads", "max-pixels",
                                 "queries", "references", "tolerance", "ground-truth", "out", "top-k", "answers"};
  for (const char* const* f = kDecisionFlags; *f; ++f) known.insert(*f);
  for (const char* const* f = kMontageFlags; *f; ++f) known.insert(*f);
  flags.AllowOnly(known);
  VPR_CHECK(flags.positional().empty(), "unexpected argument '", flags.positional().front(),
            "' (flags take their value as --name VALUE; --open-set takes it as --open-set=A:B)");
  VPR_CHECK(flags.Has("tolerance") != flags.Has("ground-truth"), "give exactly one of --tolerance and --ground-truth");
  if (flags.Has("answers")) return EvalAnswers(flags);
  const std::string out_dir = flags.Required("out");
  const std::string queries_path = flags.Required("queries"), references_path = flags.Required("references");
  const DescriptorSet queries = LoadTraverse(queries_path, flags, "queries");
  const DescriptorSet refs = LoadTraverse(references_path, flags, "references");
  VPR_CHECK(queries.vocabulary_id == refs.vocabulary_id && queries.normalization == refs.normalization,
            "queries (vocabulary ", queries.vocabulary_id, ", ", queries.normalization, ") and references (vocabulary ",
            refs.vocabulary_id, ", ", refs.normalization, ") were not encoded alike");
  const int nq = static_cast<int>(queries.descriptors.size()), nr = static_cast<int>(refs.descriptors.size());
  const GroundTruth gt = flags.Has("tolerance")
                             ? GroundTruth::FromTolerance(nq, nr, flags.Int("tolerance", 0))
                             : GroundTruth::FromFile(flags.String("ground-truth", ""), nq, nr);
  const DecisionRun run = DecisionRunFromFlags(flags, queries, queries_path, refs, references_path);
  const EvalMontage montage = EvalMontageFromFlags(flags, queries_path, queries, references_path, refs);
  std::vector<float> scores(static_cast<size_t>(nq) * nr);
  for (int q = 0; q < nq; ++q)
    for (int r = 0; r < nr; ++r)
      scores[static_cast<size_t>(q) * nr + r] = Score(queries.descriptors[q], refs.descriptors[r]);
  const EvaluationResult result =
      EvaluateScores(std::vector<double>(scores.begin(), scores.end()), nq, nr, gt, flags.Int("top-k", 10));

  std::filesystem::create_directories(out_dir);
  const std::string decisions = RunDecisions(run, queries, refs, gt, out_dir, montage);
  WriteMatchesCsv(out_dir + "/matches.csv", result, queries.names, refs.names);
  if (!flags.Has("quiet")) {
    for (int q = 0; q < nq; ++q) {
      const QueryResult& r = result.queries[q];
      std::printf("query %3d %-16s -> reference %3d %-16s score %.4f %s\n", q, queries.names[q].c_str(), r.top[0],
                  refs.names[r.top[0]].c_str(), r.top_scores[0], r.best_correct ? "correct" : "wrong");
    }
  }
  char header[256];
  std::snprintf(header, sizeof header, "queries %d, references %d, vocabulary %s, normalisation %s, ground truth %s",
                nq, nr, queries.vocabulary_id.c_str(), queries.normalization.c_str(), gt.description().c_str());
  std::printf("%s", WriteReport(out_dir, result, header, true, decisions).c_str());
  std::printf("wrote %s/matches.csv, pr_curve.csv, pr_curve.png, summary.txt, decisions.csv, pr_curves.csv, queries.csv%s\n",
              out_dir.c_str(), montage.count > 0 ? ", montage.png" : "");
  return 0;
}

}  // namespace vpr::cli
