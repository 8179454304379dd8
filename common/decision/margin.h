// Margin confidence (issue 12, section 2): how far the best answer stands above the best answer
// that is somewhere else. A place seen in several neighbouring frames scores high in all of them,
// so the runner-up that counts is the best reference outside the best one's neighbourhood.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "decision/candidate.h"

namespace vpr {

struct MarginOptions {
  int window = 3;  // W: references of the best one's source within +-W frames of it are its neighbourhood
  void Check() const;
};

// Whether reference (source, frame) lies in the neighbourhood of (best_source, best_frame): same
// source and |frame - best_frame| <= window. Other sources are always outside.
bool InNeighbourhood(const std::string& best_source, int64_t best_frame, const std::string& source, int64_t frame,
                     int window);

// Margin over a candidate list: the best's final score minus the highest final score of a candidate
// outside the best one's neighbourhood; the best is the first candidate in FinalBefore order. With
// no candidate outside, the runner-up counts as 0 (margin = best score); an empty list gives 0. The
// list is the one the caller decided on (decision/single_image.h: the re-ranked top-K), in any order.
float Margin(const std::vector<Candidate>& candidates, const MarginOptions& options);

}  // namespace vpr
