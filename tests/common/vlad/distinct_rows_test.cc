// Grouping identical rows by their bits (common/vlad/distinct_rows.h), against a pairwise comparison
// of every row with every earlier one.
#include "vlad/distinct_rows.h"

#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <random>

namespace vpr {
namespace {

// Reference: row i belongs with the first earlier row whose bytes are equal.
DistinctRows Pairwise(const std::vector<float>& rows, int n, int K) {
  DistinctRows out;
  for (int i = 0; i < n; ++i) {
    int found = -1;
    for (size_t j = 0; j < out.first.size() && found < 0; ++j)
      if (std::memcmp(&rows[i * K], &rows[out.first[j] * K], K * sizeof(float)) == 0) found = static_cast<int>(j);
    if (found < 0) {
      found = static_cast<int>(out.first.size());
      out.first.push_back(i);
    }
    out.of.push_back(found);
  }
  return out;
}

TEST(DistinctRows, ByHand) {
  // Rows (K = 2): (1,2) (3,4) (1,2) (-0,2) (3,4) (1,2) (+0,2). The last equals row 3 in value but
  // not in bits, so it is distinct: first rows 0, 1, 3, 6.
  const float z = 0.f, nz = -0.f;
  const std::vector<float> rows = {1, 2, 3, 4, 1, 2, nz, 2, 3, 4, 1, 2, z, 2};
  const DistinctRows d = FindDistinctRows(rows.data(), 7, 2);
  EXPECT_EQ(d.first, (std::vector<int>{0, 1, 3, 6}));
  EXPECT_EQ(d.of, (std::vector<int>{0, 1, 0, 2, 1, 0, 3}));
}

TEST(DistinctRows, NanRowsEqualOnlyTheSameBits) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::vector<float> rows = {nan, 1, nan, 1, -nan, 1};
  const DistinctRows d = FindDistinctRows(rows.data(), 3, 2);
  EXPECT_EQ(d.of, (std::vector<int>{0, 0, 1}));
}

TEST(DistinctRows, EmptyAndSingle) {
  EXPECT_TRUE(FindDistinctRows(nullptr, 0, 5).first.empty());
  const float one[] = {7, 8, 9};
  const DistinctRows d = FindDistinctRows(one, 1, 3);
  EXPECT_EQ(d.first, (std::vector<int>{0}));
  EXPECT_EQ(d.of, (std::vector<int>{0}));
}

TEST(DistinctRows, AgreesWithPairwiseComparison) {
  // Rows drawn from a small pool (many repeats), some then changed in one last bit: the neighbours of
  // a repeated row must stay apart. K values with and without a tail past the 8-wide hash lanes.
  std::mt19937 rng(23);
  for (int K : {1, 7, 8, 19, 384}) {
    std::uniform_real_distribution<float> val(-5.f, 5.f);
    std::vector<float> pool(10 * K);
    for (float& x : pool) x = val(rng);
    const int n = 500;
    std::vector<float> rows(static_cast<size_t>(n) * K);
    std::uniform_int_distribution<int> pick(0, 9), which(0, K - 1), nudge(0, 3);
    for (int i = 0; i < n; ++i) {
      std::copy_n(&pool[pick(rng) * K], K, &rows[i * K]);
      if (nudge(rng) == 0) {
        float& x = rows[i * K + which(rng)];
        x = std::nextafter(x, 10.f);
      }
    }
    const DistinctRows got = FindDistinctRows(rows.data(), n, K);
    const DistinctRows want = Pairwise(rows, n, K);
    EXPECT_EQ(got.first, want.first) << "K=" << K;
    EXPECT_EQ(got.of, want.of) << "K=" << K;
  }
}

}  // namespace
}  // namespace vpr
