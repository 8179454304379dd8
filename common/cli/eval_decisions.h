// `vpr eval`'s decision layer: the flags of re-ranking, margin, sequence matching, the precision to
// calibrate for and the open set, and the run that scores every decision variable.
#pragma once

#include <string>
#include <vector>

#include "cli/eval_montage.h"
#include "eval/ground_truth.h"
#include "eval/traverse_decisions.h"
#include "io/descriptor_file.h"
#include "util/flags.h"

namespace vpr::cli {

// The flags' names (for Flags::AllowOnly), their help text, and the boolean ones.
extern const char* const kDecisionFlags[];
extern const char* kDecisionFlagsHelp;

struct DecisionRun {
  TraverseDecisionOptions options;
  double precision = 0.99;       // --precision: the operating point reported for every decision
  bool open_set = false;         // --open-set
  std::string open_set_range;    // its A:B, empty for the default (the second half)
  std::string note;              // why re-ranking is off, when the files have no signatures
};

// Reads the flags; re-ranking (default on) is turned off with a note when a traverse has no region
// signatures, and refused naming the file when --rerank was given explicitly.
DecisionRun DecisionRunFromFlags(const Flags& flags, const DescriptorSet& queries, const std::string& queries_path,
                                 const DescriptorSet& references, const std::string& references_path);

// Decides every query (eval/traverse_decisions.h: the matcher's QueryDecider over an in-memory
// database of the references), scores every decision variable (and the open set), writes decisions.csv, pr_curves.csv,
// pr_curve.png and queries.csv into out_dir, and returns the table for summary.txt.
// With montage.count > 0 also montage.png (cli/eval_montage.h).
std::string RunDecisions(const DecisionRun& run, const DescriptorSet& queries, const DescriptorSet& references,
                         const GroundTruth& ground_truth, const std::string& out_dir, const EvalMontage& montage);

}  // namespace vpr::cli
