#include <cstdio>
#include <filesystem>

#include "cli/cli_support.h"
#include "cli/commands.h"
#include "eval/evaluation.h"
#include "eval/report.h"
#include "io/descriptor_file.h"
#include "io/image_folder.h"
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
  set.descriptors = EncodeImages(lv.spec, info.blob, images, encoder, TraverseOptionsFromFlags(flags, label), &zeros);
  if (zeros > 0) std::fprintf(stderr, "warning: %d %s images gave an all-zero descriptor\n", zeros, label.c_str());
  for (const auto& p : images) set.names.push_back(BaseName(p));
  set.vocabulary_id = lv.vocabulary.id();
  set.normalization = ToString(vlad.normalization);
  set.V = lv.vocabulary.V();
  set.K = lv.vocabulary.K();
  return set;
}

}  // namespace

int RunEval(int argc, char** argv) {
  const Flags flags(argc, argv, 1, {"help", "quiet"});
  if (flags.Has("help")) {
    std::printf("usage: vpr eval --queries DIR|FILE --references DIR|FILE (--tolerance T | --ground-truth FILE)\n"
                "                --out DIR [--vocab FILE] [flags]\n"
                "  Matches every query against every reference by VLAD dot product.\n"
                "  --queries, --references  image folders (encoded with --vocab) or descriptor files (vpr encode)\n"
                "  --tolerance T       reference r is correct for query i when |r - i| <= T\n"
                "  --ground-truth FILE lines 'QUERY REF [REF ...]' (0-based indices)\n"
                "  --out DIR           writes matches.csv, pr_curve.csv, pr_curve.png, summary.txt\n"
                "  --top-k K           references kept per query (default 10)\n"
                "  --quiet             no per-query lines\n%s",
                kEncoderFlagsHelp);
    return 0;
  }
  flags.AllowOnly({"help", "quiet", "vocab", "model", "norm", "power", "threads", "queries", "references",
                   "tolerance", "ground-truth", "out", "top-k"});
  VPR_CHECK(flags.Has("tolerance") != flags.Has("ground-truth"), "give exactly one of --tolerance and --ground-truth");
  const std::string out_dir = flags.Required("out");
  const DescriptorSet queries = LoadTraverse(flags.Required("queries"), flags, "queries");
  const DescriptorSet refs = LoadTraverse(flags.Required("references"), flags, "references");
  VPR_CHECK(queries.vocabulary_id == refs.vocabulary_id && queries.normalization == refs.normalization,
            "queries (vocabulary ", queries.vocabulary_id, ", ", queries.normalization, ") and references (vocabulary ",
            refs.vocabulary_id, ", ", refs.normalization, ") were not encoded alike");
  const int nq = static_cast<int>(queries.descriptors.size()), nr = static_cast<int>(refs.descriptors.size());
  const GroundTruth gt = flags.Has("tolerance")
                             ? GroundTruth::FromTolerance(nq, nr, flags.Int("tolerance", 0))
                             : GroundTruth::FromFile(flags.String("ground-truth", ""), nq, nr);
  const EvaluationResult result = Evaluate(queries.descriptors, refs.descriptors, gt, flags.Int("top-k", 10));

  std::filesystem::create_directories(out_dir);
  const std::string dir = out_dir + "/";
  WriteMatchesCsv(dir + "matches.csv", result, queries.names, refs.names);
  WritePrCurveCsv(dir + "pr_curve.csv", result.curve);
  char title[128];
  std::snprintf(title, sizeof title, "Region-VLAD  AUC-PR %.4f  R@1 %.3f", result.auc, result.recall_at_1);
  WritePrCurvePng(dir + "pr_curve.png", result.curve, title);

  if (!flags.Has("quiet")) {
    for (int q = 0; q < nq; ++q) {
      const QueryResult& r = result.queries[q];
      std::printf("query %3d %-16s -> reference %3d %-16s score %.4f %s\n", q, queries.names[q].c_str(), r.top[0],
                  refs.names[r.top[0]].c_str(), r.top_scores[0], r.best_correct ? "correct" : "wrong");
    }
  }
  char summary[512];
  std::snprintf(summary, sizeof summary,
                "queries %d, references %d, vocabulary %s, normalisation %s, ground truth %s\n"
                "AUC-PR %.4f\nRecall@1 %.4f\nRecall@5 %.4f\nRecall@10 %.4f\n",
                nq, nr, queries.vocabulary_id.c_str(), queries.normalization.c_str(), gt.description().c_str(),
                result.auc, result.recall_at_1, result.recall_at_5, result.recall_at_10);
  std::printf("%s", summary);
  FILE* f = std::fopen((dir + "summary.txt").c_str(), "w");
  VPR_CHECK(f != nullptr, "cannot write '", dir, "summary.txt'");
  std::fputs(summary, f);
  std::fclose(f);
  std::printf("wrote %smatches.csv, pr_curve.csv, pr_curve.png, summary.txt\n", dir.c_str());
  return 0;
}

}  // namespace vpr::cli
