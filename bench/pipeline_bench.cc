// vpr_bench_pipeline: per-stage cost of the core pipeline (decode, preprocess, forward, regions,
// regional features, VLAD, Score) on a Gardens Point traverse, and the traverse throughput of
// EncodeImages on all cores against one. The targets it reports, at the shipped default (its own
// defaults: fire7/concat, N=400, V=256): regions + VLAD <= 2 ms per image, and
// (forward + regions + features + VLAD) / forward <= 1.3. Re-ranking is not part of these stages.
#include <opencv2/core/utility.hpp>

#include <cstdio>
#include <thread>

#include "bench_setup.h"
#include "bench_stats.h"
#include "io/image_folder.h"
#include "pipeline_stages.h"
#include "util/check.h"
#include "util/command_line.h"
#include "util/flag_checks.h"
#include "vlad/kmeans.h"

namespace vpr::bench {
namespace {

// The shipped default model; its spec's default blob, the library's N (RegionOptions) and V
// (KMeansOptions) complete the setting the speed targets are stated for (docs/results.md).
constexpr const char* kDefaultModel = "squeezenet1.1_places365";

// A vocabulary trained at the library's size (KMeansOptions: V=256), not VocabularySource's 128.
VocabularySource LibraryVocabulary() {
  VocabularySource source;
  source.words = KMeansOptions{}.clusters;
  return source;
}

// What the benchmark is told (defaults: the shipped default, the setting the speed targets are stated for).
struct PipelineBenchSettings {
  std::string images;                 // --images DIR: traverse to time; empty = Gardens Point day_left
  int frames = 200;                   // --frames N: first N images only
  int repeats = 1;                    // --repeats R: passes over the images for the stage timings
  VocabularySource vocabulary = LibraryVocabulary();  // --vocab FILE (else trained from --train-images), --words
  std::string model = kDefaultModel;  // --model NAME
  std::string blob;                   // --blob NAME; empty = the model spec's (fire7/concat for the default)
  int regions = RegionOptions{}.top_n;  // --regions N (the library's)
  int pairs = 20000;                  // --pairs P: descriptor pairs timed for Score
  std::string clock = "wall";         // --clock wall|cpu
  bool no_throughput = false;         // --no-throughput: skip the EncodeImages throughput runs
};

void Bind(CLI::App& app, PipelineBenchSettings* s) {
  app.add_option("--images", s->images,
                 "traverse to time (default $VPR_SHARED_DIR/datasets/gardens_point_walking/day_left)")
      ->type_name("DIR")
      ->check(InputFolder());
  app.add_option("--frames", s->frames, "first N images only")->type_name("N")->check(InRange(1, 1000000));
  app.add_option("--repeats", s->repeats, "passes over the images for the stage timings")
      ->type_name("R")
      ->check(InRange(1, 1000));
  AddVocabularySourceFlags(app, &s->vocabulary);
  app.add_option("--model", s->model, "model spec")->type_name("NAME");
  app.add_option("--blob", s->blob, "feature blob (default: the model spec's, fire7/concat for the default model)")
      ->type_name("NAME");
  app.add_option("--regions", s->regions, "regions per image")->type_name("N");
  app.add_option("--pairs", s->pairs, "descriptor pairs timed for Score")->type_name("P")->check(InRange(1, 100000000));
  app.add_option("--clock", s->clock,
                 "clock of the stage timings 1-7: wall, or cpu (this thread's CPU time, which leaves out time spent "
                 "waiting for a core held by another process, not cache sharing; forward' and Score stay on the "
                 "wall clock)")
      ->type_name("wall|cpu")
      ->check(OneOf({"wall", "cpu"}));
  app.add_flag("--no-throughput", s->no_throughput, "skip the EncodeImages throughput runs");
}

// The "Parallel framework:" entry of OpenCV's build information (pthreads, TBB, OpenMP...).
std::string OpenCvParallelFramework() {
  const std::string info = cv::getBuildInformation();
  const std::string key = "Parallel framework:";
  const size_t at = info.find(key);
  if (at == std::string::npos) return "unknown";
  const size_t begin = info.find_first_not_of(' ', at + key.size());
  return info.substr(begin, info.find('\n', begin) - begin);
}

// Per-stage table and the summary lines of the targets; `forward_mt` is forward with OpenCV's threads.
void PrintStages(const StageSamples& s, ClockKind clock, const Stats& forward_mt, int opencv_threads,
                 const std::vector<VladDescriptor>& d, const IndexPairs& pairs, int V, int top_n) {
  const ScoreTiming score = MeasureScore(d, pairs, Score);
  const double shared_words = SharedWords(d, pairs);
  double words = 0.0;
  for (const auto& x : d) words += static_cast<double>(x.words.size()) / static_cast<double>(d.size());

  std::printf("\nPer-stage cost, ms per image, SINGLE-THREADED (cv::setNumThreads(1)), %zu samples each, %s:\n",
              s.decode.size(), ToString(clock));
  PrintStatsHeader("ms");
  const Stats decode = Summarize(s.decode), pre = Summarize(s.preprocess), fwd = Summarize(s.forward);
  const Stats reg = Summarize(s.regions), feat = Summarize(s.features), vlad = Summarize(s.vlad);
  const Stats together = Summarize(s.together);
  PrintStatsRow("1 decode (cv::imread)", decode);
  PrintStatsRow("2 resize + blob (FeatureNetwork::Preprocess)", pre);
  PrintStatsRow("3 forward (FeatureNetwork::Forward)", fwd);
  PrintStatsRow("4 regions (DetectRegions)", reg);
  PrintStatsRow("  4' all regions (FindAll + SelectTopRegions)", Summarize(s.every_region), 1.0, 3,
                s.mismatches ? "" : "(same regions as 4; every level labelled)");
  PrintStatsRow("5 regional features (RegionalFeatures)", feat);
  PrintStatsRow("6 VLAD (EncodeVlad)", vlad);
  PrintStatsRow("  6a of which Vocabulary::Assign", Summarize(s.assign));
  PrintStatsRow("7 regions+features+VLAD (PlaceEncoder::Encode)", together);
  char note[160];
  std::snprintf(note, sizeof note, "(%zu pairs, %.1f shared words; untimed loop %.2f us/pair)", pairs.size(),
                shared_words, score.batched_us);
  PrintStatsRow("8 Score per pair, in MICROseconds, wall", Summarize(score.samples), 1e3, 2, note);
  PrintStatsRow("3' forward, OpenCV DEFAULT threads (" + std::to_string(opencv_threads) + "), wall", forward_mt);
  std::printf("  regions: %.0f found per image on average, %d kept; descriptors: %.1f of %d words non-empty%s\n",
              s.regions_found / static_cast<double>(s.every_region.size()), top_n, words, V,
              s.mismatches ? "; WARNING: Encode() or FindAllRegions+SelectTopRegions differed from the stages" : "");

  std::printf("\nSummary (medians, single-threaded, %s):\n", ToString(clock));
  std::printf("  regions + VLAD = %.3f ms per image (target <= 2 ms): %s  [stage 7; stages 4+5+6 = %.3f ms]\n",
              together.median, together.median <= 2.0 ? "MET" : "NOT MET", reg.median + feat.median + vlad.median);
  const double ratio = (fwd.median + together.median) / fwd.median;
  std::printf("  whole per-image cost / bare forward pass = %.3f (target <= 1.3x): %s  "
              "[(forward + regions + features + VLAD) / forward]\n",
              ratio, ratio <= 1.3 ? "MET" : "NOT MET");
  const double front = decode.median + pre.median + fwd.median;
  std::printf("  with image loading: (decode + preprocess + forward + regions + VLAD) / (decode + preprocess + "
              "forward) = %.3f\n",
              (front + together.median) / front);
  std::printf("  with OpenCV's default threads in forward: (forward' + regions + VLAD) / forward' = %.3f\n",
              (forward_mt.median + together.median) / forward_mt.median);
}

void PrintThroughput(const ModelSpec& spec, const std::string& blob, const std::vector<std::string>& images,
                     const PlaceEncoder& encoder, int opencv_threads) {
  const int cores = static_cast<int>(std::thread::hardware_concurrency());
  std::printf("\nTraverse throughput, EncodeImages over %zu images (decode..VLAD, network loading included):\n",
              images.size());
  const double all_default = EncodeThroughput(spec, blob, images, encoder, 0, opencv_threads);
  const double all_single = EncodeThroughput(spec, blob, images, encoder, 0, 1);
  const double one_default = EncodeThroughput(spec, blob, images, encoder, 1, opencv_threads);
  const double one_single = EncodeThroughput(spec, blob, images, encoder, 1, 1);
  cv::setNumThreads(opencv_threads);
  std::printf("  %d workers (all cores), OpenCV default threads (as the library runs): %7.1f images/s\n", cores,
              all_default);
  std::printf("  %d workers (all cores), cv::setNumThreads(1):                        %7.1f images/s\n", cores,
              all_single);
  std::printf("  1 worker, OpenCV default threads:                                  %7.1f images/s\n", one_default);
  std::printf("  1 worker, cv::setNumThreads(1) (fully single-threaded):            %7.1f images/s\n", one_single);
  std::printf("  speed-up, all cores (library default) / fully single-threaded = %.2fx\n", all_default / one_single);
}

int Run(const PipelineBenchSettings& settings) {
  const bool images_given = !settings.images.empty();
  const std::string images_dir = images_given ? settings.images : GardensPointDir("day_left");
  const int frames = settings.frames, repeats = settings.repeats, pairs = settings.pairs;
  const ClockKind clock = ParseClockKind(settings.clock);
  VocabularySource source = settings.vocabulary;
  const bool train_images_given = !source.train_images.empty();
  if (!train_images_given) source.train_images = GardensPointDir("day_right");
  RegionOptions regions;
  const int library_top_n = regions.top_n;
  regions.top_n = settings.regions;
  regions.Check();
  const ModelSpec spec = FindModelSpec(settings.model);
  const std::string blob = !settings.blob.empty() ? settings.blob : spec.default_blob;

  // Only the shared defaults may be absent (skip); a folder named on the command line must exist.
  std::vector<std::string> dirs;
  if (!images_given) dirs.push_back(images_dir);
  if (source.file.empty() && !train_images_given) dirs.push_back(source.train_images);
  const std::string missing = MissingSharedData(spec, dirs);
  if (!missing.empty()) {
    std::printf("vpr_bench_pipeline: skipped: %s (shared data absent; set VPR_SHARED_DIR, now '%s')\n",
                missing.c_str(), SharedDir().c_str());
    return 0;
  }
  std::vector<std::string> images = ListImages(images_dir);
  if (static_cast<int>(images.size()) > frames) images.resize(frames);
  VPR_CHECK(images.size() >= 2, "bench: ", images_dir, " holds one image; Score needs two");

  const int opencv_threads = cv::getNumThreads();
  std::string how;
  const Vocabulary vocabulary = PrepareVocabulary(spec, blob, regions, source, &how);  // on all cores
  const PlaceEncoder encoder(vocabulary, regions, VladOptions{});
  FeatureNetwork net(spec, blob);
  const cv::Mat first = ReadImage(images[0]);
  const FeatureMaps probe = net.Compute(first);
  std::printf("vpr_bench_pipeline: model %s, blob %s (%dx%dx%d at %dx%d), N=%d, V=%d, K=%d, VLAD %s\n",
              spec.name.c_str(), blob.c_str(), probe.K, probe.H, probe.W, spec.input_width, spec.input_height,
              regions.top_n, vocabulary.V(), vocabulary.K(), ToString(VladOptions{}.normalization).c_str());
  std::printf("images: %s, %zu frames (%dx%d) x %d repeats\n", images_dir.c_str(), images.size(), first.cols,
              first.rows, repeats);
  std::printf("vocabulary: %s\n", how.c_str());
  const int library_words = KMeansOptions{}.clusters;
  if (blob != spec.default_blob || regions.top_n != library_top_n || vocabulary.V() != library_words)
    std::printf("note: the library's defaults are blob %s, N=%d, V=%d (time them with --blob %s --regions %d "
                "--words %d)\n",
                spec.default_blob.c_str(), library_top_n, library_words, spec.default_blob.c_str(), library_top_n,
                library_words);
  std::printf("OpenCV %s, parallel framework '%s', default threads %d, %u cores\n", CV_VERSION,
              OpenCvParallelFramework().c_str(), opencv_threads, std::thread::hardware_concurrency());
  std::fflush(stdout);

  cv::setNumThreads(1);
  const StageSamples s = MeasureStages(net, encoder, images, repeats, clock);
  const IndexPairs score_pairs = ScorePairs(s.descriptors.size(), static_cast<size_t>(pairs));
  cv::setNumThreads(opencv_threads);
  const Stats forward_mt = Summarize(MeasureForward(net, images));
  cv::setNumThreads(1);
  PrintStages(s, clock, forward_mt, opencv_threads, s.descriptors, score_pairs, vocabulary.V(), regions.top_n);
  if (!settings.no_throughput) PrintThroughput(spec, blob, images, encoder, opencv_threads);
  return 0;
}

}  // namespace
}  // namespace vpr::bench

int main(int argc, char** argv) {
  CLI::App app{"Per-stage timings (median, p90, mean, min in ms per image) of the Region-VLAD pipeline.",
               "vpr_bench_pipeline"};
  vpr::SetUpCommandLine(app);
  vpr::bench::PipelineBenchSettings settings;
  vpr::bench::Bind(app, &settings);
  return vpr::RunMain(app, argc, argv, [&] { return vpr::bench::Run(settings); });
}
