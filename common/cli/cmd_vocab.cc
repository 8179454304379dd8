#include <cstdio>
#include <cstring>
#include <unistd.h>

#include "cli/cli_support.h"
#include "cli/commands.h"
#include "io/image_folder.h"
#include "io/vocabulary_file.h"
#include "util/check.h"
#include "vlad/kmeans.h"

namespace vpr::cli {

namespace {

const char* kTrainHelp =
    "usage: vpr vocab train --model NAME --images DIR [--images DIR ...] --out FILE [flags]\n"
    "  Learns V regional words by k-means over the regional features of the images.\n"
    "  --model NAME|PATH  model spec (vpr models lists them)\n"
    "  --blob NAME        feature blob (default: the spec's)\n"
    "  --images DIR       training images; repeat for several folders\n"
    "  --out FILE         vocabulary file to write\n"
    "  --words V          vocabulary size (default 256, best measured; the paper: 64, 128, 256)\n"
    "  --regions N        regions per image (default 400, best measured; the paper: 200 or 400)\n"
    "  --step Q           quantisation step of the region levels (default 1.0)\n"
    "  --iterations I     Lloyd iterations at most (default 100)\n"
    "  --seed S           k-means seed (default 20190101)\n"
    "  --threads T        worker threads (default: all cores)\n"
    "  --max-pixels N     an image whose header says more than N pixels is refused before decoding\n"
    "                     (default 50000000)\n";

int Train(int argc, char** argv) {
  const Flags flags(argc, argv, 1, {"help"});
  if (flags.Has("help")) {
    std::printf("%s", kTrainHelp);
    return 0;
  }
  flags.AllowOnly({"help", "model", "blob", "images", "out", "words", "regions", "step", "iterations", "seed",
                   "threads", "max-pixels"});
  const ModelSpec spec = FindModelSpec(flags.Required("model"));
  const std::string blob = flags.String("blob", spec.default_blob);
  const std::string out = flags.Required("out");
  RegionOptions regions;
  regions.top_n = flags.Int("regions", regions.top_n);
  regions.step = static_cast<float>(flags.Double("step", regions.step));
  regions.Check();
  KMeansOptions km;
  km.clusters = flags.Int("words", km.clusters);
  km.max_iterations = flags.Int("iterations", km.max_iterations);
  km.seed = static_cast<uint64_t>(flags.Double("seed", static_cast<double>(km.seed)));
  km.Check();
  const auto dirs = flags.All("images");
  VPR_CHECK(!dirs.empty(), "missing required flag --images (see --help)");
  std::vector<std::string> images;
  for (const auto& d : dirs) {
    const auto more = ListImages(d);
    images.insert(images.end(), more.begin(), more.end());
  }
  std::fprintf(stderr, "vocab train: %zu images, model %s, blob %s, N=%d, q=%g, V=%d\n", images.size(),
               spec.name.c_str(), blob.c_str(), regions.top_n, regions.step, km.clusters);
  const RegionalFeatureSet features =
      CollectRegionalFeatures(spec, blob, images, regions, TraverseOptionsFromFlags(flags, "regional features"));
  std::fprintf(stderr, "vocab train: %d regional features of K=%d; k-means...\n", features.n, features.K);
  const bool tty = isatty(fileno(stderr));
  const KMeansResult result = KMeans(features.data.data(), features.n, features.K, km, [tty](int it, int changed) {
    // In place on a terminal; every 10th iteration in a log.
    if (tty) std::fprintf(stderr, "\rk-means iteration %d: %d assignments changed   ", it, changed);
    else if (it % 10 == 0 || changed == 0) std::fprintf(stderr, "k-means iteration %d: %d assignments changed\n", it, changed);
    std::fflush(stderr);
  });
  if (tty) std::fprintf(stderr, "\n");
  Vocabulary vocabulary({spec.name, blob, regions.top_n, regions.step}, km.clusters, features.K, result.centroids);
  WriteVocabulary(out, vocabulary);
  std::printf("wrote %s: id %s, V=%d, K=%d, %s; %d iterations%s, inertia %.6g\n", out.c_str(), vocabulary.id().c_str(),
              vocabulary.V(), vocabulary.K(), vocabulary.info().ToString().c_str(), result.iterations,
              result.converged ? " (converged)" : "", result.inertia);
  return 0;
}

int Info(int argc, char** argv) {
  const Flags flags(argc, argv, 1, {"help"});
  if (flags.Has("help") || flags.positional().size() != 1) {
    std::printf("usage: vpr vocab info FILE\n  Prints a vocabulary's id, V, K and what it was learned for.\n");
    return flags.Has("help") ? 0 : 2;
  }
  const Vocabulary v = ReadVocabulary(flags.positional()[0]);
  std::printf("id %s\nV %d\nK %d\nmodel %s\nblob %s\nregions N %d\nstep q %g\n", v.id().c_str(), v.V(), v.K(),
              v.info().model_id.c_str(), v.info().blob.c_str(), v.info().top_n, v.info().step);
  return 0;
}

}  // namespace

int RunVocab(int argc, char** argv) {
  if (argc >= 2 && !std::strcmp(argv[1], "train")) return Train(argc - 1, argv + 1);
  if (argc >= 2 && !std::strcmp(argv[1], "info")) return Info(argc - 1, argv + 1);
  std::printf("usage: vpr vocab train [flags]   learn a vocabulary (vpr vocab train --help)\n"
              "       vpr vocab info FILE       describe a vocabulary file\n");
  return argc >= 2 && !std::strcmp(argv[1], "--help") ? 0 : 2;
}

}  // namespace vpr::cli
