// Top-k selection of scored references: best score first, ties to the lower id.
#pragma once

#include <algorithm>
#include <vector>

#include "db/reference_database.h"

namespace vpr {

// The order of results: higher score first, then lower id. A NaN score ranks below every number
// (it can only come from overflowing values; the comparison must stay a strict weak order).
bool RanksBefore(const Match& a, const Match& b);

// The min(k, candidates.size()) best candidates in RanksBefore order, by partial selection
// (nth_element, then sorting only the k kept): O(n + k log k).
std::vector<Match> SelectTopK(std::vector<Match> candidates, int k);

// The k best of the matches offered one by one, in RanksBefore order, without holding the others:
// one comparison for a match that does not make it, O(log k) for one that does. Collectors of
// disjoint sets merge exactly (offer one's results to the other): the order is total.
class TopKCollector {
 public:
  explicit TopKCollector(int k) : k_(static_cast<size_t>(std::max(k, 0))) { heap_.reserve(k_); }
  void Offer(const Match& m) {
    if (heap_.size() < k_) {
      heap_.push_back(m);
      std::push_heap(heap_.begin(), heap_.end(), RanksBefore);  // front: the worst kept
    } else if (k_ > 0 && !(m.score < heap_.front().score) && RanksBefore(m, heap_.front())) {
      // The score test rejects most offers in one comparison (a NaN on either side falls through).
      std::pop_heap(heap_.begin(), heap_.end(), RanksBefore);
      heap_.back() = m;
      std::push_heap(heap_.begin(), heap_.end(), RanksBefore);
    }
  }
  // The kept matches, best first; the collector is empty afterwards.
  std::vector<Match> Take() {
    std::sort(heap_.begin(), heap_.end(), RanksBefore);
    return std::move(heap_);
  }

 private:
  size_t k_;
  std::vector<Match> heap_;
};

}  // namespace vpr
