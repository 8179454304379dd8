// The timed loops of vpr_bench_pipeline: each stage of the pipeline on its own, one sample per image.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "bench_stats.h"
#include "cnn/feature_network.h"
#include "pipeline/place_encoder.h"

namespace vpr::bench {

// One sample per image and pass, in ms, with whatever cv::setNumThreads the caller set.
struct StageSamples {
  std::vector<double> decode, preprocess, forward, regions, features, vlad, together;
  std::vector<double> every_region;  // FindAllRegions + SelectTopRegions: the rule with every region labelled
  std::vector<double> assign;        // Vocabulary::Assign, part of stage 6, timed again on its own
  double regions_found = 0.0;        // FindAllRegions output, summed over the samples
  int mismatches = 0;  // Encode() or FindAllRegions + SelectTopRegions != the stage-by-stage results (a bug)
  std::vector<VladDescriptor> descriptors;  // first pass, image order
};

// Decode, preprocess, forward, regions, features, VLAD, then PlaceEncoder::Encode of the same maps,
// and the sub-stages, for every image `repeats` times (after one untimed warm-up image).
StageSamples MeasureStages(FeatureNetwork& net, const PlaceEncoder& encoder, const std::vector<std::string>& images,
                           int repeats, ClockKind clock);

// Forward alone on the wall clock (OpenCV's pool may do the work); inputs prepared outside the clock.
std::vector<double> MeasureForward(FeatureNetwork& net, const std::vector<std::string>& images);

using ScoreFunction = float (*)(const VladDescriptor&, const VladDescriptor&);
using IndexPairs = std::vector<std::pair<size_t, size_t>>;

// Pairs (i, j), i < j, of `count` descriptors, at most `max_pairs`; throws when there are none.
IndexPairs ScorePairs(size_t count, size_t max_pairs);

struct ScoreTiming {
  std::vector<double> samples;  // each call timed on its own, ms, wall clock
  double batched_us = 0.0;      // mean of one untimed loop over the same pairs (no clock overhead)
};
ScoreTiming MeasureScore(const std::vector<VladDescriptor>& d, const IndexPairs& pairs, ScoreFunction score);

// Mean number of words the two descriptors of a pair share.
double SharedWords(const std::vector<VladDescriptor>& d, const IndexPairs& pairs);

// Images per second of the library's EncodeImages over `images` (network loading included), with
// `workers` threads (0 = all cores) and cv::setNumThreads(opencv_threads).
double EncodeThroughput(const ModelSpec& spec, const std::string& blob, const std::vector<std::string>& images,
                        const PlaceEncoder& encoder, int workers, int opencv_threads);

}  // namespace vpr::bench
