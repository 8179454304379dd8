#include "db_gardens_point.h"

#include <cstdio>

#include "bench_setup.h"
#include "db/reference_database.h"
#include "eval/evaluation.h"
#include "eval/ground_truth.h"
#include "io/image_folder.h"
#include "pipeline/traverse_encoder.h"

namespace vpr::bench {

GardensPointDescriptors EncodeGardensPoint(int iterations, bool with_night_right, std::string* why_not) {
  GardensPointDescriptors gp;
  const ModelSpec spec = FindModelSpec("squeezenet1.1_places365");
  const std::string blob = "fire6/concat";
  RegionOptions regions;
  regions.top_n = 200;
  std::vector<std::string> dirs = {GardensPointDir("day_right"), GardensPointDir("day_left")};
  if (with_night_right) dirs.push_back(GardensPointDir("night_right"));
  *why_not = MissingSharedData(spec, dirs);
  if (!why_not->empty()) return gp;
  VocabularySource source;
  source.train_images = dirs[0];
  source.words = 128;
  source.iterations = iterations;
  const Vocabulary vocabulary = PrepareVocabulary(spec, blob, regions, source, &gp.vocabulary);
  const PlaceEncoder encoder(vocabulary, regions, VladOptions{});
  TraverseOptions traverse;
  traverse.show_progress = false;
  gp.day_left = EncodeImages(spec, blob, ListImages(dirs[1]), encoder, traverse);
  if (with_night_right) gp.night_right = EncodeImages(spec, blob, ListImages(dirs[2]), encoder, traverse);
  return gp;
}

namespace {

// Every reference ranked for every query by the database, as EvaluateRankings takes them.
std::vector<QueryResult> RankAll(const GardensPointDescriptors& gp, bool half) {
  DatabaseOptions options;
  options.vocabulary_id = "gardens-point";
  options.V = gp.night_right[0].V;
  options.K = gp.night_right[0].K;
  options.half_precision = half;
  const auto db = CreateDatabase(options);
  for (const VladDescriptor& d : gp.night_right) db->Add(ReferenceInfo{}, d);  // ids 1..n in order
  SearchParams params;
  params.k = static_cast<int>(gp.night_right.size());
  std::vector<QueryResult> rankings;
  for (const VladDescriptor& q : gp.day_left) {
    QueryResult r;
    for (const Match& m : db->Search(q, params)) {
      r.top.push_back(static_cast<int>(m.id - 1));
      r.top_scores.push_back(m.score);
    }
    rankings.push_back(std::move(r));
  }
  return rankings;
}

}  // namespace

void PrintHalfPrecisionAuc(const GardensPointDescriptors& gp) {
  const int n_q = static_cast<int>(gp.day_left.size()), n_r = static_cast<int>(gp.night_right.size());
  const GroundTruth truth = GroundTruth::FromTolerance(n_q, n_r, 2);
  const std::vector<QueryResult> full = RankAll(gp, false), half = RankAll(gp, true);
  int same_best = 0;
  for (int q = 0; q < n_q; ++q) same_best += full[q].top[0] == half[q].top[0];
  const EvaluationResult a = EvaluateRankings(full, truth), b = EvaluateRankings(half, truth);
  std::printf("\nHalf precision on Gardens Point (day_left queries vs night_right references, squeezenet1.1_places365 "
              "fire6/concat, N=200, V=128 from day_right; %s):\n",
              gp.vocabulary.c_str());
  std::printf("  float32 database: AUC-PR %.4f  R@1 %.3f\n", a.auc, a.recall_at_1);
  std::printf("  float16 database: AUC-PR %.4f  R@1 %.3f\n", b.auc, b.recall_at_1);
  std::printf("  AUC change %+.5f; same best match on %d of %d queries\n", b.auc - a.auc, same_best, n_q);
}

}  // namespace vpr::bench
