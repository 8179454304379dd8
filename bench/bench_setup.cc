#include "bench_setup.h"

#include <filesystem>
#include <sstream>

#include "bench_stats.h"
#include "io/image_folder.h"
#include "io/vocabulary_file.h"
#include "pipeline/traverse_encoder.h"
#include "util/flag_checks.h"
#include "vlad/kmeans.h"

namespace vpr::bench {

std::string GardensPointDir(const std::string& traverse) {
  return SharedDir() + "/datasets/gardens_point_walking/" + traverse;
}

std::string MissingSharedData(const ModelSpec& spec, const std::vector<std::string>& image_dirs) {
  namespace fs = std::filesystem;
  if (!fs::is_regular_file(spec.WeightsPath())) return "model weights " + spec.WeightsPath() + " not found";
  if (spec.format == "caffe" && !fs::is_regular_file(spec.ConfigPath()))
    return "model prototxt " + spec.ConfigPath() + " not found";
  for (const auto& dir : image_dirs)
    if (!fs::is_directory(dir)) return "image folder " + dir + " not found";
  return "";
}

void AddVocabularySourceFlags(CLI::App& app, VocabularySource* source) {
  app.add_option("--vocab", source->file, "vocabulary to use (default: train one on --train-images)")
      ->type_name("FILE")
      ->check(InputFile());
  app.add_option("--train-images", source->train_images, "vocabulary training images (default .../day_right)")
      ->type_name("DIR")
      ->check(InputFolder());
  app.add_option("--words", source->words, "vocabulary size when training (the setting of the targets)")
      ->type_name("V");
  app.add_option("--iterations", source->iterations, "k-means iterations at most when training")->type_name("I");
}

Vocabulary PrepareVocabulary(const ModelSpec& spec, const std::string& blob, const RegionOptions& regions,
                             const VocabularySource& source, std::string* how) {
  std::ostringstream line;
  if (!source.file.empty()) {
    Vocabulary vocabulary = ReadVocabulary(source.file);
    vocabulary.CheckCompatible({spec.name, blob, regions.top_n, regions.step}, vocabulary.K());
    line << "read from " << source.file << " (id " << vocabulary.id() << ")";
    if (how) *how = line.str();
    return vocabulary;
  }
  const Stopwatch clock;
  TraverseOptions traverse;
  traverse.show_progress = false;
  const RegionalFeatureSet features =
      CollectRegionalFeatures(spec, blob, ListImages(source.train_images), regions, traverse);
  const double features_s = clock.ElapsedMs() / 1e3;
  KMeansOptions km;
  km.clusters = source.words;
  km.max_iterations = source.iterations;
  const KMeansResult result = KMeans(features.data.data(), features.n, features.K, km);
  Vocabulary vocabulary({spec.name, blob, regions.top_n, regions.step}, source.words, features.K, result.centroids);
  line << "trained from " << source.train_images << ": " << features.n << " regional features (" << features_s
       << " s), k-means " << result.iterations << " iterations" << (result.converged ? " (converged)" : "") << ", "
       << clock.ElapsedMs() / 1e3 << " s in all";
  if (how) *how = line.str();
  return vocabulary;
}

}  // namespace vpr::bench
