// Sequence matching on a real query stream that runs faster than the reference traverse
// (common/decision/sequence_matcher.h): Gardens Point day_left against night_right with every 5th
// query frame dropped and the rest renumbered, so the stream moves 1.25 reference frames per query
// frame. The speed search (0.8 .. 1.25) must keep Recall@1 within 0.05 of the synchronised stream.
// Needs the shared data (skips without); a small vocabulary (V = 32 from 8 day_right frames) keeps
// it to the 400 forward passes.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "decision/sequence_matcher.h"
#include "pipeline/traverse_encoder.h"
#include "testing/test_support.h"
#include "vlad/kmeans.h"

namespace vpr {
namespace {

std::string Frame(const std::string& traverse, int i) {
  char name[32];
  std::snprintf(name, sizeof name, "Image%03d.jpg", i);
  return testing::SharedDataDir() + "/datasets/gardens_point_walking/" + traverse + "/" + name;
}

// Sequence Recall@1 (tolerance 2) of a query stream: `frames` are the original day_left frames of the
// stream's queries, which are pushed with frame numbers 0, 1, 2, ...
double SequenceRecallAt1(const std::vector<float>& scores, int references, const std::vector<int>& frames,
                         const SequenceOptions& options) {
  SequenceMatcher matcher(options);
  int hits = 0;
  for (size_t j = 0; j < frames.size(); ++j) {
    const float* row = &scores[static_cast<size_t>(frames[j]) * references];
    std::vector<SourceScores> s = {{"night_right", 0, std::vector<float>(row, row + references)}};
    const SequenceResult r = matcher.Push(static_cast<int64_t>(j), 0, std::move(s));
    hits += r.valid && std::abs(r.best.frame - frames[j]) <= 2;
  }
  return static_cast<double>(hits) / static_cast<double>(frames.size());
}

TEST(SequenceGardensPoint, FasterQueryStreamKeepsRecall) {
  const std::string root = testing::SharedDataDir();
  if (!std::filesystem::is_directory(root + "/models/squeezenet1.1_places365") ||
      !std::filesystem::is_directory(root + "/datasets/gardens_point_walking/day_left"))
    GTEST_SKIP() << "needs $VPR_SHARED_DIR/models/squeezenet1.1_places365 and Gardens Point (VPR_SHARED_DIR=" << root
                 << ")";
  const ModelSpec spec = FindModelSpec("squeezenet1.1_places365");
  const RegionOptions regions;  // the shipped N
  TraverseOptions quiet;
  quiet.threads = 2;
  quiet.show_progress = false;
  std::vector<std::string> train;
  for (int i = 0; i < 200; i += 25) train.push_back(Frame("day_right", i));
  const RegionalFeatureSet f = CollectRegionalFeatures(spec, "", train, regions, quiet);
  KMeansOptions km;
  km.clusters = 32;
  km.max_iterations = 30;
  const Vocabulary vocab({spec.name, spec.default_blob, regions.top_n, regions.step}, km.clusters, f.K,
                         KMeans(f.data.data(), f.n, f.K, km).centroids);
  const PlaceEncoder encoder(vocab, regions, VladOptions{});
  std::vector<std::string> queries, references;
  for (int i = 0; i < 200; ++i) {
    queries.push_back(Frame("day_left", i));
    references.push_back(Frame("night_right", i));
  }
  const std::vector<VladDescriptor> q = EncodeImages(spec, "", queries, encoder, quiet);
  const std::vector<VladDescriptor> r = EncodeImages(spec, "", references, encoder, quiet);
  const int nr = static_cast<int>(r.size());
  std::vector<float> scores(q.size() * r.size());
  for (size_t i = 0; i < q.size(); ++i)
    for (int j = 0; j < nr; ++j) scores[i * nr + j] = Score(q[i], r[j]);

  std::vector<int> synchronised, faster;
  for (int i = 0; i < 200; ++i) {
    synchronised.push_back(i);
    if (i % 5 != 4) faster.push_back(i);  // 160 queries over 200 reference frames: speed 1.25
  }
  const SequenceOptions defaults;  // L = 10, speeds 0.8 .. 1.25
  SequenceOptions speed_one = defaults;
  speed_one.min_speed = speed_one.max_speed = 1.f;
  const double sync = SequenceRecallAt1(scores, nr, synchronised, defaults);
  const double fast = SequenceRecallAt1(scores, nr, faster, defaults);
  const double fast_speed_one = SequenceRecallAt1(scores, nr, faster, speed_one);
  int single = 0;
  for (int i = 0; i < 200; ++i) {
    int best = 0;
    for (int j = 1; j < nr; ++j)
      if (scores[static_cast<size_t>(i) * nr + j] > scores[static_cast<size_t>(i) * nr + best]) best = j;
    single += std::abs(best - i) <= 2;
  }
  std::printf("Recall@1: single image %.3f; sequence L=10: synchronised %.3f, every 5th frame dropped %.3f "
              "(speed 1 only: %.3f)\n",
              single / 200.0, sync, fast, fast_speed_one);
  EXPECT_GT(sync, single / 200.0);  // sequences help at all with this vocabulary
  EXPECT_NEAR(fast, sync, 0.05);
}

}  // namespace
}  // namespace vpr
