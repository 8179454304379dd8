// Real Gardens Point descriptors for the database benchmark: the word statistics its synthetic
// references copy, and the AUC of a float against a half-precision database.
#pragma once

#include <string>
#include <vector>

#include "vlad/vlad_descriptor.h"

namespace vpr::bench {

struct GardensPointDescriptors {
  std::vector<VladDescriptor> day_left, night_right;  // night_right empty unless asked for
  std::string vocabulary;                             // how the vocabulary was made
};

// squeezenet1.1_places365 fire6/concat, N=200, V=128, global normalisation, vocabulary trained from
// day_right with at most `iterations` k-means iterations. Empty (with `why_not` set) when the shared
// data are absent.
GardensPointDescriptors EncodeGardensPoint(int iterations, bool with_night_right, std::string* why_not);

// day_left queries against night_right references in a float and a half-precision database, AUC-PR
// at tolerance 2 through vpr::EvaluateRankings; prints both.
void PrintHalfPrecisionAuc(const GardensPointDescriptors& gp);

}  // namespace vpr::bench
