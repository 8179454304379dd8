#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>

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
#include "util/command_line.h"
#include "util/flag_checks.h"
#include "util/log.h"

namespace vpr::cli {

namespace {

// What `vpr eval` is told.
struct EvalSettings {
  EncoderSettings encoder;     // --vocab (for image folders), --model, --norm, --power, --workers
  std::string queries;         // --queries DIR|FILE: image folder or descriptor file
  std::string references;      // --references DIR|FILE
  int tolerance = -1;          // --tolerance T: reference r is correct for query i when |r - i| <= T; -1 = not given
  std::string ground_truth;    // --ground-truth FILE: lines 'QUERY REF [REF ...]' (0-based)
  std::string out;             // --out DIR: matches.csv, pr_curve.csv, pr_curve.png, summary.txt
  int top_k = 10;              // --top-k: references kept per query
  std::string answers;         // --answers FILE: score a matcher's answers (vpr-extractor --answers-csv) instead
  bool quiet = false;          // --quiet: no per-query lines
  DecisionSettings decisions;  // --rerank, --margin-window, --sequence, --precision, --open-set, ...
  MontageSettings montage;     // --montage N, --montage-on, --query-images, --reference-images

  void Check() const;
  GroundTruth Truth(int queries, int references) const {
    return tolerance >= 0 ? GroundTruth::FromTolerance(queries, references, tolerance)
                          : GroundTruth::FromFile(ground_truth, queries, references);
  }
};

void EvalSettings::Check() const {
  VPR_CHECK((tolerance >= 0) != !ground_truth.empty(), "give exactly one of --tolerance and --ground-truth");
  if (answers.empty()) {
    VPR_CHECK(!queries.empty() && !references.empty(), "give --queries and --references (or --answers FILE)");
  } else {
    VPR_CHECK(queries.empty() && references.empty(),
              "--answers replaces --queries and --references: give one or the other");
  }
  VPR_CHECK(top_k >= 1, "--top-k must be at least 1, got ", top_k);
  encoder.vlad.Check();
  decisions.Check();
  montage.Check();
}

// A traverse given as an image folder (encoded now) or as a descriptor file from `vpr encode`.
DescriptorSet LoadTraverse(const std::string& path, const EncoderSettings& encoding, const std::string& label) {
  if (std::filesystem::is_regular_file(path)) {
    DescriptorSet set = ReadDescriptorSet(path);
    if (!encoding.vocab.empty()) {
      const LoadedVocabulary lv = LoadVocabularyAndModel(encoding);
      VPR_CHECK(set.vocabulary_id == lv.vocabulary.id(), "descriptor file '", path, "' was made with vocabulary ",
                set.vocabulary_id, ", not ", lv.vocabulary.id());
    }
    return set;
  }
  const LoadedVocabulary lv = LoadVocabularyAndModel(encoding);
  const VladOptions& vlad = encoding.vlad;
  const VocabularyInfo& info = lv.vocabulary.info();
  const PlaceEncoder encoder(lv.vocabulary, {info.top_n, info.step}, vlad);
  const std::vector<std::string> images = ListImages(path);
  DescriptorSet set;
  int zeros = 0;
  set.descriptors =
      EncodeImages(lv.spec, info.blob, images, encoder, TraverseOptionsOf(encoding, label), &zeros, &set.signatures);
  set.region_code = kRegionCodeName;
  if (zeros > 0) LogWarn(zeros, " ", label, " images gave an all-zero descriptor");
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
// match by cosine (as the offline one scores the cosines); the decision table every decision
// variable the answers carry (eval/answer_decisions.h).
int EvalAnswers(const EvalSettings& e) {
  const std::string& path = e.answers;
  std::vector<AnswerRecord> rows = ReadAnswersCsv(path);
  VPR_CHECK(!rows.empty(), "answers file '", path, "' holds no query");
  std::sort(rows.begin(), rows.end(), [](const AnswerRecord& a, const AnswerRecord& b) { return a.frame < b.frame; });
  std::vector<QueryResult> rankings(rows.size());
  int64_t max_ref = 0;
  for (size_t i = 0; i < rows.size(); ++i) {
    const AnswerRecord& r = rows[i];
    VPR_CHECK(r.frame == static_cast<int64_t>(i), "answers file '", path, "': query frames must be 0..",
              rows.size() - 1, " once each (found frame ", r.frame, " at position ", i, ")");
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
  const GroundTruth gt = e.Truth(nq, nr);
  const EvaluationResult result = EvaluateRankings(std::move(rankings), gt);
  if (!e.quiet) {
    for (int q = 0; q < nq; ++q)
      std::printf("query %3d -> reference frame %3d cosine %.4f %s\n", q, result.queries[q].top[0],
                  result.queries[q].top_scores[0], result.queries[q].best_correct ? "correct" : "wrong");
  }
  std::vector<DecisionMetrics> metrics;
  for (const DecisionSamples& s : AnswerDecisionSamples(rows, path))
    metrics.push_back(EvaluateDecision(s, gt, e.decisions.precision));
  std::filesystem::create_directories(e.out);
  WriteDecisionsCsv(e.out + "/decisions.csv", metrics, nullptr);
  WritePrCurvesCsv(e.out + "/pr_curves.csv", metrics);
  WritePrCurvesPng(e.out + "/pr_curve.png", metrics, "Region-VLAD decisions (services)");
  std::string decisions = "decisions: from the matcher's answers (decided on " + rows.front().decided_on + ")\n";
  decisions += DecisionTable(metrics, nullptr);
  std::printf("%s", WriteReport(e.out, result,
                                "queries " + std::to_string(nq) + " answered by the matcher (" + path +
                                    "), ground truth " + gt.description(),
                                false, decisions)
                        .c_str());
  return 0;
}

int Eval(const EvalSettings& e) {
  if (!e.answers.empty()) return EvalAnswers(e);
  const DescriptorSet queries = LoadTraverse(e.queries, e.encoder, "queries");
  const DescriptorSet refs = LoadTraverse(e.references, e.encoder, "references");
  VPR_CHECK(queries.vocabulary_id == refs.vocabulary_id && queries.normalization == refs.normalization,
            "queries (vocabulary ", queries.vocabulary_id, ", ", queries.normalization, ") and references (vocabulary ",
            refs.vocabulary_id, ", ", refs.normalization, ") were not encoded alike");
  const int nq = static_cast<int>(queries.descriptors.size()), nr = static_cast<int>(refs.descriptors.size());
  const GroundTruth gt = e.Truth(nq, nr);
  const DecisionRun run = DecisionRunOf(e.decisions, queries, e.queries, refs, e.references);
  const EvalMontage montage = EvalMontageOf(e.montage, e.encoder, e.queries, queries, e.references, refs);
  std::vector<float> scores(static_cast<size_t>(nq) * nr);
  for (int q = 0; q < nq; ++q)
    for (int r = 0; r < nr; ++r)
      scores[static_cast<size_t>(q) * nr + r] = Score(queries.descriptors[q], refs.descriptors[r]);
  const EvaluationResult result =
      EvaluateScores(std::vector<double>(scores.begin(), scores.end()), nq, nr, gt, e.top_k);

  std::filesystem::create_directories(e.out);
  const std::string decisions = RunDecisions(run, queries, refs, gt, e.out, montage);
  WriteMatchesCsv(e.out + "/matches.csv", result, queries.names, refs.names);
  if (!e.quiet) {
    for (int q = 0; q < nq; ++q) {
      const QueryResult& r = result.queries[q];
      std::printf("query %3d %-16s -> reference %3d %-16s score %.4f %s\n", q, queries.names[q].c_str(), r.top[0],
                  refs.names[r.top[0]].c_str(), r.top_scores[0], r.best_correct ? "correct" : "wrong");
    }
  }
  char header[256];
  std::snprintf(header, sizeof header, "queries %d, references %d, vocabulary %s, normalisation %s, ground truth %s",
                nq, nr, queries.vocabulary_id.c_str(), queries.normalization.c_str(), gt.description().c_str());
  std::printf("%s", WriteReport(e.out, result, header, true, decisions).c_str());
  std::printf(
      "wrote %s/matches.csv, pr_curve.csv, pr_curve.png, summary.txt, decisions.csv, pr_curves.csv, "
      "queries.csv%s\n",
      e.out.c_str(), montage.count > 0 ? ", montage.png" : "");
  return 0;
}

}  // namespace

void AddEvalCommand(CLI::App& vpr, Commands& commands) {
  CLI::App* app =
      AddCommand(vpr, "eval", "match a query traverse against a reference traverse; AUC-PR, Recall@k, plots");
  Explain(app,
          "Matches every query against every reference by VLAD dot product and writes matches.csv, "
          "pr_curve.csv, pr_curve.png and summary.txt into --out; or, with --answers, scores the answers "
          "a running matcher gave (vpr-extractor --answers-csv; query i = frame i). The summary's first lines "
          "(AUC-PR, Recall@k) are the cosine ranking's; a table of every decision variable follows (also "
          "decisions.csv, pr_curves.csv, queries.csv; pr_curve.png draws them together).");
  auto e = std::make_shared<EvalSettings>();
  app->add_option("--queries", e->queries, "image folder (encoded with --vocab) or descriptor file (vpr encode)")
      ->type_name("DIR|FILE")
      ->check(CLI::ExistingPath);
  app->add_option("--references", e->references, "image folder or descriptor file")
      ->type_name("DIR|FILE")
      ->check(CLI::ExistingPath);
  app->add_option("--tolerance", e->tolerance, "reference r is correct for query i when |r - i| <= T")
      ->type_name("T")
      ->default_str("")
      ->check(InRange(0, 1000000));
  app->add_option("--ground-truth", e->ground_truth, "lines 'QUERY REF [REF ...]' (0-based indices)")
      ->type_name("FILE")
      ->check(InputFile());
  app->add_option("--out", e->out, "folder to write the reports into (made if needed)")
      ->type_name("DIR")
      ->required()
      ->check(OutputFolder());
  app->add_option("--top-k", e->top_k, "references kept per query")->type_name("K");
  app->add_option("--answers", e->answers,
                  "a matcher's answers (vpr-extractor --answers-csv) instead of "
                  "--queries/--references")
      ->type_name("FILE")
      ->check(InputFile());
  app->add_flag("--quiet", e->quiet, "no per-query lines");
  e->encoder.Bind(*app, false);
  e->decisions.Bind(*app);
  e->montage.Bind(*app);
  app->final_callback([e] { e->Check(); });
  commands.push_back({app, [e] { return Eval(*e); }});
}

}  // namespace vpr::cli
