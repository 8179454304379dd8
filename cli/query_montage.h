// `vpr query --montage FILE`: the picture of `vpr eval --montage` for the queries just asked, each
// query beside the reference the matcher chose, with the inlier region matches drawn. The matcher
// does not send region boxes back, so the chosen reference's image is encoded here again (from
// --reference-images, found by the frame_id it was enrolled with) and verified against the query's
// regions as the matcher's re-ranking does.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "cli/dds_support.h"
#include "eval/decision_montage.h"

namespace vpr::cli {

// Most queries one picture holds (one pair each); a traverse belongs to `vpr eval --montage`.
constexpr size_t kMaxMontageQueries = 32;

// What the montage flags of `vpr query` say.
struct QueryMontageSettings {
  std::string path;              // --montage FILE: the PNG to write; empty = none
  std::string reference_images;  // --reference-images DIR: the enrolled images, by the file names they were enrolled as
  std::string query_images;      // --query-images DIR: the images of a --descriptors file
  float tolerance = 2.0f;        // --montage-tolerance: cells; the matcher's --rerank-tolerance

  void Bind(CLI::App& app);
  void Check(const InputSettings& inputs) const;  // the flags that go with --montage, and --vocab
};

// The pairs of one `vpr query` run. Everything a pair needs is checked when it is added, so a
// missing image fails the command before the picture is written, naming the file.
class QueryMontage {
 public:
  // Loads the model and places the cells (one forward pass of the first query). Throws naming the
  // flag or file that is missing, and when there are more than kMaxMontageQueries queries.
  QueryMontage(const QueryMontageSettings& settings, const InputSettings& inputs, const Inputs& in);

  // The pair of query i and its best match (none without matches).
  void Add(size_t i, const client::QueryAnswer& answer);
  // Writes the PNG; returns the line `vpr query` prints.
  std::string Write() const;

 private:
  QueryMontageSettings settings_;
  const InputSettings& inputs_;
  const Inputs& in_;
  LoadedVocabulary model_;
  CellGeometry geometry_;
  std::vector<std::string> query_images_;  // one per query
  MontageSection section_;
};

}  // namespace vpr::cli
