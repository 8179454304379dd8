// Region signatures built by hand for the tests of re-ranking: codes with chosen bits set, so that
// every code distance can be counted by hand, and boxes chosen for known displacements.
#pragma once

#include <cstdint>
#include <vector>

#include "rerank/region_code.h"
#include "rerank/region_signature.h"

namespace vpr::testing {

struct HandRegion {
  std::vector<int> bits;  // set bits of the code
  int r0, r1, c0, c1;     // box
};

inline RegionSignature MakeSignature(const std::vector<HandRegion>& regions) {
  RegionSignature s;
  s.code_bytes = kRegionCodeBytes;
  for (const HandRegion& h : regions) {
    s.boxes.insert(s.boxes.end(), {static_cast<uint8_t>(h.r0), static_cast<uint8_t>(h.r1), static_cast<uint8_t>(h.c0),
                                   static_cast<uint8_t>(h.c1)});
    std::vector<uint8_t> code(kRegionCodeBytes, 0);
    for (int b : h.bits) code[b / 8] |= static_cast<uint8_t>(1u << (b % 8));
    s.codes.insert(s.codes.end(), code.begin(), code.end());
    ++s.count;
  }
  s.Validate();
  return s;
}

inline std::vector<int> Range(int first, int last) {  // [first, last]
  std::vector<int> v;
  for (int i = first; i <= last; ++i) v.push_back(i);
  return v;
}
inline std::vector<int> Join(std::vector<int> a, const std::vector<int>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// Query regions q0..q5 and reference regions r0..r4. Code distances (bits in one and not the other):
//   q0 {0..9}      r0 {0..8}: 1     r4 {0..4, 400..403}: 9 ({5..9} and {400..403})
//   q1 {100..109}  r1 {100..108}: 1
//   q2 {200..209}  r2 {200..207, 500}: 3
//   q3 {300..309}  r3 {300..309}: 0
//   q4 {0..4, 400..404}  r4: 1, r0: 9 ({5..8} and {400..404})
//   q5 {0..7}      r0: 1 (a tie with q0: r0 keeps the lower index q0), r4: 7 -> q5's nearest is r0,
//                  r0's nearest is q0: not mutual.
// Every other pair is at least 10 apart. Box-centre displacements (query minus reference), cells:
//   q0 [2,4)x[5,7) centre (3, 6)       r0 [2,4)x[3,5) (3, 4)     -> (0, 2)
//   q1 [6,8)x[8,10) (7, 9)             r1 [6,8)x[6,8) (7, 7)     -> (0, 2)
//   q2 [0,3)x[2,5) (1.5, 3.5)          r2 [0,2)x[0,2) (1, 1)     -> (0.5, 2.5)
//   q3 [9,10)x[9,12) (9.5, 10.5)       r3 [8,10)x[9,10) (9, 9.5) -> (0.5, 1)
//   q4 [0,1)x[0,1) (0.5, 0.5)          r4 [5,7)x[5,7) (6, 6)     -> (-5.5, -5.5)
inline RegionSignature HandQuery() {
  return MakeSignature({{Range(0, 9), 2, 4, 5, 7},
               {Range(100, 109), 6, 8, 8, 10},
               {Range(200, 209), 0, 3, 2, 5},
               {Range(300, 309), 9, 10, 9, 12},
               {Join(Range(0, 4), Range(400, 404)), 0, 1, 0, 1},
               {Range(0, 7), 3, 5, 3, 5}});
}
inline RegionSignature HandReference() {
  return MakeSignature({{Range(0, 8), 2, 4, 3, 5},
               {Range(100, 108), 6, 8, 6, 8},
               {Join(Range(200, 207), {500}), 0, 2, 0, 2},
               {Range(300, 309), 8, 10, 9, 10},
               {Join(Range(0, 4), Range(400, 403)), 5, 7, 5, 7}});
}

}  // namespace vpr::testing
