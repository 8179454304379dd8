// A faster EncodeVlad, prototyped here to measure the gain before the library adopts it; the
// benchmark compares its descriptors with the library's.
#pragma once

#include "vlad/vlad_descriptor.h"
#include "vlad/vlad_encoder.h"
#include "vlad/vocabulary.h"

namespace vpr::bench {

// Same contract as vpr::EncodeVlad and the same word assignment (Vocabulary::Assign). What differs:
// residuals summed only into the blocks of the words in use (not a dense V x K array zeroed per
// image), the finiteness check folded into one flag, and sqrt for the default power 0.5 instead of
// std::pow (~10x cheaper; equal to within one double ulp, invisible after rounding to float).
VladDescriptor EncodeVladPrototype(const Vocabulary& vocabulary, const float* features, int n,
                                   const VladOptions& options);

// Largest |a - b| over the values of two descriptors; infinity when their words differ.
double MaxDifference(const VladDescriptor& a, const VladDescriptor& b);

}  // namespace vpr::bench
