#include "pipeline_stages.h"

#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>

#include "bench_stats.h"
#include "pipeline/traverse_encoder.h"
#include "util/check.h"

namespace vpr::bench {

namespace {
bool SameDescriptor(const VladDescriptor& a, const VladDescriptor& b) {
  return a.words == b.words && a.values == b.values;
}

// The same regions in the same order, every field equal.
bool SameRegions(const std::vector<Region>& a, const std::vector<Region>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    const Region &x = a[i], &y = b[i];
    if (x.map != y.map || x.first_pixel != y.first_pixel || x.level != y.level || x.pixels != y.pixels ||
        x.energy != y.energy || x.r0 != y.r0 || x.r1 != y.r1 || x.c0 != y.c0 || x.c1 != y.c1)
      return false;
  }
  return true;
}
}  // namespace

StageSamples MeasureStages(FeatureNetwork& net, const PlaceEncoder& encoder, const std::vector<std::string>& images,
                           int repeats, ClockKind clock_kind) {
  StageSamples s;
  net.Forward(net.Preprocess(ReadImage(images[0])));  // warm-up: OpenCV allocates its buffers on the first pass
  for (int r = 0; r < repeats; ++r) {
    for (const auto& path : images) {
      Stopwatch clock(clock_kind);
      const cv::Mat image = cv::imread(path, cv::IMREAD_COLOR);
      s.decode.push_back(clock.ElapsedMs());
      VPR_CHECK(!image.empty(), "bench: could not decode ", path);
      clock.Restart();
      const cv::Mat input = net.Preprocess(image);
      s.preprocess.push_back(clock.ElapsedMs());
      clock.Restart();
      const FeatureMaps maps = net.Forward(input);
      s.forward.push_back(clock.ElapsedMs());
      clock.Restart();
      const std::vector<Region> regions = DetectRegions(maps, encoder.region_options());
      s.regions.push_back(clock.ElapsedMs());
      clock.Restart();
      const std::vector<float> features = RegionalFeatures(maps, regions);
      s.features.push_back(clock.ElapsedMs());
      clock.Restart();
      VladDescriptor staged = EncodeVlad(encoder.vocabulary(), features.data(), static_cast<int>(regions.size()),
                                         encoder.vlad_options());
      s.vlad.push_back(clock.ElapsedMs());
      clock.Restart();
      VladDescriptor whole = encoder.Encode(maps);
      s.together.push_back(clock.ElapsedMs());
      s.mismatches += !SameDescriptor(staged, whole);
      clock.Restart();
      std::vector<Region> all = FindAllRegions(maps, encoder.region_options().step);
      const size_t found = all.size();
      const std::vector<Region> top = SelectTopRegions(std::move(all), encoder.region_options().top_n);
      s.every_region.push_back(clock.ElapsedMs());
      s.regions_found += static_cast<double>(found);
      clock.Restart();
      const std::vector<int32_t> assigned =
          encoder.vocabulary().Assign(features.data(), static_cast<int>(regions.size()));
      s.assign.push_back(clock.ElapsedMs());
      s.mismatches += !SameRegions(top, regions) || assigned.size() != regions.size();
      if (r == 0) s.descriptors.push_back(std::move(whole));
    }
  }
  return s;
}

std::vector<double> MeasureForward(FeatureNetwork& net, const std::vector<std::string>& images) {
  std::vector<double> out;
  net.Forward(net.Preprocess(ReadImage(images[0])));
  for (const auto& path : images) {
    const cv::Mat input = net.Preprocess(ReadImage(path));
    const Stopwatch clock;
    net.Forward(input);
    out.push_back(clock.ElapsedMs());
  }
  return out;
}

IndexPairs ScorePairs(size_t count, size_t max_pairs) {
  IndexPairs pairs;
  for (size_t i = 0; i < count && pairs.size() < max_pairs; ++i)
    for (size_t j = i + 1; j < count && pairs.size() < max_pairs; ++j) pairs.emplace_back(i, j);
  VPR_CHECK(!pairs.empty(), "bench: Score needs at least two descriptors (use --frames 2 or more)");
  return pairs;
}

ScoreTiming MeasureScore(const std::vector<VladDescriptor>& d, const IndexPairs& pairs, ScoreFunction score) {
  volatile float sink = 0.f;
  ScoreTiming t;
  t.samples.reserve(pairs.size());
  for (const auto& [i, j] : pairs) {
    const Stopwatch clock;
    const float v = score(d[i], d[j]);
    t.samples.push_back(clock.ElapsedMs());
    sink = sink + v;
  }
  const Stopwatch batch;
  for (const auto& [i, j] : pairs) sink = sink + score(d[i], d[j]);
  t.batched_us = batch.ElapsedMs() * 1e3 / static_cast<double>(pairs.size());
  return t;
}

double SharedWords(const std::vector<VladDescriptor>& d, const IndexPairs& pairs) {
  double shared = 0.0;
  for (const auto& [i, j] : pairs)
    for (WordId w : d[i].words) shared += std::binary_search(d[j].words.begin(), d[j].words.end(), w);
  return shared / static_cast<double>(pairs.size());
}

double EncodeThroughput(const ModelSpec& spec, const std::string& blob, const std::vector<std::string>& images,
                        const PlaceEncoder& encoder, int workers, int opencv_threads) {
  cv::setNumThreads(opencv_threads);
  TraverseOptions options;
  options.threads = workers;
  options.show_progress = false;
  const Stopwatch clock;
  const auto descriptors = EncodeImages(spec, blob, images, encoder, options);
  return static_cast<double>(descriptors.size()) / (clock.ElapsedMs() / 1e3);
}

}  // namespace vpr::bench
