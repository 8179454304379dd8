// `vpr eval`'s decision layer: the flags of re-ranking, margin, sequence matching, the precision to
// calibrate for and the open set, and the run that scores every decision variable.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "cli/eval_montage.h"
#include "decision/sequence_matcher.h"
#include "decision/single_image.h"
#include "eval/ground_truth.h"
#include "eval/traverse_decisions.h"
#include "io/descriptor_file.h"

namespace vpr::cli {

// What the decision flags say (bound by Bind; defaults from the library's options).
struct DecisionSettings {
  int rerank = SingleImageOptions{}.candidates;             // --rerank K: re-score the K best by cosine; 0 = off
  float rerank_tolerance = SingleImageOptions{}.tolerance;  // --rerank-tolerance T: cells
  float rerank_weight = SingleImageOptions{}.weight;        // --rerank-weight W
  int margin_window = MarginOptions{}.window;               // --margin-window W: frames
  int sequence = 0;                                         // --sequence L: queries per sequence; 0 = off
  std::string sequence_speeds;                              // --sequence-speeds MIN:MAX[:STEP]; "" = the library's
  int sequence_max_gap = static_cast<int>(SequenceOptions{}.max_frame_gap);  // --sequence-max-gap G: frames
  double precision = 0.99;     // --precision P: the operating point reported
  std::string open_set_range;  // --open-set[=A:B]: "" (or "true") = the second half

  void Bind(CLI::App& app);
  void Check() const;        // names the flag; run once parsing is done
  bool RerankGiven() const;  // --rerank was given (command line or config file), not only defaulted
  bool OpenSet() const;      // --open-set was given (a config file's "open-set = false" is off)

  const CLI::Option* rerank_flag = nullptr;    // set by Bind
  const CLI::Option* open_set_flag = nullptr;  // set by Bind
};

struct DecisionRun {
  TraverseDecisionOptions options;
  double precision = 0.99;     // --precision: the operating point reported for every decision
  bool open_set = false;       // --open-set
  std::string open_set_range;  // its A:B, empty for the default (the second half)
  std::string note;            // why re-ranking is off, when the files have no signatures
};

// The run the settings ask for; re-ranking (default on) is turned off with a note when a traverse
// has no region signatures, and refused naming the file when --rerank was given explicitly.
DecisionRun DecisionRunOf(const DecisionSettings& settings, const DescriptorSet& queries,
                          const std::string& queries_path, const DescriptorSet& references,
                          const std::string& references_path);

// Decides every query (eval/traverse_decisions.h: the matcher's QueryDecider over an in-memory
// database of the references), scores every decision variable (and the open set), writes decisions.csv,
// pr_curves.csv, pr_curve.png and queries.csv into out_dir, and returns the table for summary.txt.
// With montage.count > 0 also montage.png (cli/eval_montage.h).
std::string RunDecisions(const DecisionRun& run, const DescriptorSet& queries, const DescriptorSet& references,
                         const GroundTruth& ground_truth, const std::string& out_dir, const EvalMontage& montage);

}  // namespace vpr::cli
