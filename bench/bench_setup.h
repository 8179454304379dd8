// What the benchmarks need before they time anything: the shared data (or a reason to skip) and a
// vocabulary, trained on the spot or read from a file.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "cnn/model_spec.h"
#include "regions/region_detector.h"
#include "vlad/vocabulary.h"

namespace vpr::bench {

// $VPR_SHARED_DIR/datasets/gardens_point_walking/<traverse>.
std::string GardensPointDir(const std::string& traverse);

// Empty when the model's files and every folder in `image_dirs` exist; otherwise what is missing, for
// a "skipped" message (the shared data are not part of the project and may be absent).
std::string MissingSharedData(const ModelSpec& spec, const std::vector<std::string>& image_dirs);

struct VocabularySource {
  std::string file;               // read this vocabulary file when set, else train
  std::string train_images;       // folder whose regional features train it
  int words = 128;                // V
  int iterations = 100;           // k-means Lloyd iterations at most
};

// --vocab FILE, --train-images DIR, --words V, --iterations I bound to `source` (an empty
// train_images means Gardens Point day_right, filled in by the benchmark).
void AddVocabularySourceFlags(CLI::App& app, VocabularySource* source);

// A vocabulary for (spec, blob, regions): read from `source.file` (checked compatible) or trained with
// vpr::KMeans over the regional features of `source.train_images`, on all cores. `how` receives one
// line saying which, for the report.
Vocabulary PrepareVocabulary(const ModelSpec& spec, const std::string& blob, const RegionOptions& regions,
                             const VocabularySource& source, std::string* how);

}  // namespace vpr::bench
