// `vpr eval --montage N`: a picture of the N most and the N least confident decisions of one
// decision variable, each query beside the reference it chose with the inlier region matches drawn
// (eval/decision_montage.h), written to montage.png beside the other reports.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "cli/cli_support.h"
#include "eval/decision_montage.h"
#include "eval/ground_truth.h"
#include "eval/traverse_decisions.h"
#include "io/descriptor_file.h"
#include "io/image_decode.h"

namespace vpr::cli {

// What the montage flags say.
struct MontageSettings {
  int montage = 0;                    // --montage N: pairs per column; 0 = no montage
  std::string montage_on = "margin";  // --montage-on NAME: the decision whose confidence orders them
  std::string query_images;           // --query-images DIR: the images of a query descriptor file
  std::string reference_images;       // --reference-images DIR: those of a reference descriptor file

  void Bind(CLI::App& app);
  void Check() const;  // the flags that go with --montage N without it

  const CLI::Option* montage_on_flag = nullptr;  // set by Bind
};

struct EvalMontage {
  int count = 0;                              // --montage N: pairs per column; 0 = no montage
  std::string decision = "margin";            // --montage-on: the variable whose confidence orders them
  std::vector<std::string> query_images;      // one path per query
  std::vector<std::string> reference_images;  // one per reference
  uint64_t max_pixels = kDefaultMaxPixels;    // --max-pixels: larger images are refused before decoding
  CellGeometry geometry;                      // feature-map cells -> image pixels
};

// The montage `settings` ask for. The images are the folders given as --queries / --references, or
// with descriptor files those of --query-images / --reference-images (file names from the descriptor
// file); the map geometry comes from --vocab's model and blob (`encoder`; one forward pass of the
// first query image). Throws naming the flag or file that is missing, before any decision is computed.
EvalMontage EvalMontageOf(const MontageSettings& settings, const EncoderSettings& encoder,
                          const std::string& queries_path, const DescriptorSet& queries,
                          const std::string& references_path, const DescriptorSet& references);

// Where the feature-map cells of `lv`'s model and blob lie in an image: one forward pass of `image`
// gives the maps' size.
CellGeometry CellGeometryOf(const LoadedVocabulary& lv, const std::string& image, uint64_t max_pixels);

// Writes out_dir/montage.png for `decisions` (and their variables, `samples`); returns its path.
std::string WriteEvalMontage(const EvalMontage& montage, const TraverseDecisionOptions& options,
                             const std::vector<DecisionSamples>& samples, const std::vector<QueryDecision>& decisions,
                             const DescriptorSet& queries, const DescriptorSet& references,
                             const GroundTruth& ground_truth, const std::string& out_dir);

}  // namespace vpr::cli
