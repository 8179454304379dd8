#include <unistd.h>

#include <cstdio>
#include <memory>

#include "cli/cli_support.h"
#include "cli/commands.h"
#include "io/image_folder.h"
#include "io/vocabulary_file.h"
#include "util/check.h"
#include "util/command_line.h"
#include "util/flag_checks.h"
#include "util/log.h"
#include "vlad/kmeans.h"

namespace vpr::cli {

namespace {

// What `vpr vocab train` is told.
struct TrainSettings {
  std::string model;                // --model NAME|PATH: model spec (vpr models lists them)
  std::string blob;                 // --blob: feature blob; empty = the spec's
  std::vector<std::string> images;  // --images DIR, repeatable: training images
  std::string out;                  // --out FILE: vocabulary file to write
  RegionOptions regions;            // --regions N, --step Q
  KMeansOptions kmeans;             // --words V, --iterations I, --seed S
  int workers = 0;                  // --workers: encoding workers, one network each; 0 = one per core
  uint64_t max_pixels = kDefaultMaxPixels;  // --max-pixels: larger images are refused before decoding
};

int Train(const TrainSettings& t) {
  const ModelSpec spec = FindModelSpec(t.model);
  const std::string blob = t.blob.empty() ? spec.default_blob : t.blob;
  std::vector<std::string> images;
  for (const auto& d : t.images) {
    const auto more = ListImages(d);
    images.insert(images.end(), more.begin(), more.end());
  }
  LogInfo("vocab train: ", images.size(), " images, model ", spec.name, ", blob ", blob, ", N=", t.regions.top_n,
          ", q=", t.regions.step, ", V=", t.kmeans.clusters);
  TraverseOptions traverse;
  traverse.threads = t.workers;
  traverse.max_pixels = t.max_pixels;
  traverse.label = "regional features";
  const RegionalFeatureSet features = CollectRegionalFeatures(spec, blob, images, t.regions, traverse);
  LogInfo("vocab train: ", features.n, " regional features of K=", features.K, "; k-means...");
  const bool tty = isatty(fileno(stderr));
  const KMeansResult result =
      KMeans(features.data.data(), features.n, features.K, t.kmeans, [tty](int it, int changed) {
        // A progress line in place on a terminal; every 10th iteration in a log.
        if (tty) {
          std::fprintf(stderr, "\rk-means iteration %d: %d assignments changed   ", it, changed);
          std::fflush(stderr);
        } else if (it % 10 == 0 || changed == 0) {
          LogInfo("k-means iteration ", it, ": ", changed, " assignments changed");
        }
      });
  if (tty) std::fprintf(stderr, "\n");
  Vocabulary vocabulary({spec.name, blob, t.regions.top_n, t.regions.step}, t.kmeans.clusters, features.K,
                        result.centroids);
  WriteVocabulary(t.out, vocabulary);
  std::printf("wrote %s: id %s, V=%d, K=%d, %s; %d iterations%s, inertia %.6g\n", t.out.c_str(),
              vocabulary.id().c_str(), vocabulary.V(), vocabulary.K(), vocabulary.info().ToString().c_str(),
              result.iterations, result.converged ? " (converged)" : "", result.inertia);
  return 0;
}

int Info(const std::string& file) {
  const Vocabulary v = ReadVocabulary(file);
  std::printf("id %s\nV %d\nK %d\nmodel %s\nblob %s\nregions N %d\nstep q %g\n", v.id().c_str(), v.V(), v.K(),
              v.info().model_id.c_str(), v.info().blob.c_str(), v.info().top_n, v.info().step);
  return 0;
}

}  // namespace

void AddVocabCommands(CLI::App& vpr, Commands& commands) {
  CLI::App* vocab = AddCommand(vpr, "vocab", "train a vocabulary (vocab train) or describe one (vocab info)");
  vocab->require_subcommand(1);

  CLI::App* train = AddCommand(*vocab, "train", "learn V regional words by k-means over the images' regional features");
  auto t = std::make_shared<TrainSettings>();
  train->add_option("--model", t->model, "model spec (vpr models lists them)")->type_name("NAME|PATH")->required();
  train->add_option("--blob", t->blob, "feature blob; default: the spec's")->type_name("NAME");
  train->add_option("--images", t->images, "training images")
      ->type_name("DIR")
      ->required()
      ->check(InputFolder())
      ->allow_extra_args(false);
  train->add_option("--out", t->out, "vocabulary file to write")->type_name("FILE")->required()->check(OutputFile());
  train->add_option("--words", t->kmeans.clusters, "vocabulary size V (the paper: 64, 128, 256; 256 measured best)")
      ->type_name("V");
  train->add_option("--regions", t->regions.top_n, "regions per image N (the paper: 200 or 400; 400 measured best)")
      ->type_name("N");
  train->add_option("--step", t->regions.step, "quantisation step q of the region levels")->type_name("Q");
  train->add_option("--iterations", t->kmeans.max_iterations, "Lloyd iterations at most")->type_name("I");
  train->add_option("--seed", t->kmeans.seed, "k-means seed")->type_name("S");
  AddEncoderFlags(*train, {nullptr, nullptr, nullptr, &t->workers, &t->max_pixels}, false);
  train->final_callback([t] {
    t->regions.Check();
    t->kmeans.Check();
  });
  commands.push_back({train, [t] { return Train(*t); }});

  CLI::App* info = AddCommand(*vocab, "info", "print a vocabulary's id, V, K and what it was learned for");
  auto file = std::make_shared<std::string>();
  info->add_option("FILE", *file, "vocabulary file")->required()->check(InputFile());
  commands.push_back({info, [file] { return Info(*file); }});
}

}  // namespace vpr::cli
