// VLAD of an image's regional features over a vocabulary (the paper, section III-C, eq. 7-12).
#pragma once

#include <string>

#include "vlad/vlad_descriptor.h"
#include "vlad/vocabulary.h"

namespace vpr {

enum class VladNormalization {
  kGlobal,  // signed power, then one L2 norm over all V*K values (the published code; default)
  kIntra,   // signed power, then L2 per non-empty word, then global L2 (eq. 9-12 read that way)
};

VladNormalization ParseNormalization(const std::string& name);  // "global" | "intra"; throws otherwise
std::string ToString(VladNormalization n);

struct VladOptions {
  VladNormalization normalization = VladNormalization::kGlobal;
  float power = 0.5f;  // gamma of the signed power normalisation sign(v)|v|^gamma; 1 disables it
  void Check() const;
};

// Hard-assigns each of the n regional features (n x K, row-major) to its nearest word, sums the
// residuals f - c_u per word, then normalises. Words no region fell into are absent from the result.
// A descriptor whose every value is zero (no regions, or residuals that cancel) is returned with all
// values zero, never NaN; `all_zero`, if given, reports it.
VladDescriptor EncodeVlad(const Vocabulary& vocabulary, const float* features, int n, const VladOptions& options,
                          bool* all_zero = nullptr);

}  // namespace vpr
