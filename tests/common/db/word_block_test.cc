// One word's rows (common/db/word_block.h) across several storage chunks (db/row_chunks.h): rows
// read back and dot products against a double-precision reference over ranges that cross chunk
// boundaries, compaction across chunks, and memory within one chunk of what the rows need.
#include "db/word_block.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace vpr {
namespace {

constexpr int kK = 384;  // 170 float rows or 341 half rows per 256 KiB chunk

std::vector<float> RowValues(size_t r) {
  std::mt19937 rng(static_cast<uint32_t>(1000 + r));
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  std::vector<float> v(kK);
  for (float& x : v) x = u(rng);
  return v;
}

double ReferenceDot(const std::vector<float>& a, const std::vector<float>& b) {
  double s = 0;
  for (int k = 0; k < kK; ++k) s += static_cast<double>(a[k]) * b[k];
  return s;
}

class WordBlockTest : public ::testing::TestWithParam<bool> {};

TEST_P(WordBlockTest, RowsAndDotsAcrossChunksAndCompaction) {
  const bool half = GetParam();
  WordBlock block(kK, half);
  const size_t per_chunk = RowChunks<float>::kChunkBytes / (kK * (half ? sizeof(Half) : sizeof(float)));
  const size_t n = 5 * per_chunk + 37;
  std::vector<std::vector<float>> stored;  // as the block holds them (rounded in half precision)
  for (size_t r = 0; r < n; ++r) {
    block.ReserveOneMore();
    const std::vector<float> v = RowValues(r);
    block.Append(static_cast<SlotIndex>(2 * r), v.data());  // slots 0, 2, 4, ...
    std::vector<float> back(kK);
    block.CopyRow(r, back.data());
    if (!half) {
      EXPECT_EQ(back, v) << "row " << r;
    }
    stored.push_back(back);
  }
  ASSERT_EQ(block.rows(), n);
  // Only the last chunk has room to spare.
  EXPECT_LE(block.memory_bytes(), (n + per_chunk) * block.row_bytes() + 2 * n * sizeof(SlotIndex) + 4096);
  EXPECT_EQ(block.LowerRow(7), 4u);  // first row with slot >= 7 is slot 8
  EXPECT_EQ(block.FindRow(8), 4u);
  EXPECT_EQ(block.FindRow(7), block.rows());

  const std::vector<float> query = RowValues(99999);
  auto check_range = [&](size_t begin, size_t end) {
    std::vector<float> scores(2 * n, 0.f);
    block.AddDots(query.data(), begin, end, scores.data());
    for (size_t r = 0; r < n; ++r) {
      const double expected = r >= begin && r < end ? ReferenceDot(stored[r], query) : 0.0;
      ASSERT_NEAR(scores[2 * r], expected, 1e-4) << "row " << r << " of range [" << begin << ", " << end << ")";
    }
  };
  check_range(0, n);
  check_range(per_chunk - 3, 3 * per_chunk + 5);  // starts and ends inside chunks, spans two boundaries
  check_range(2 * per_chunk, 2 * per_chunk);      // empty

  // Drop every third row and the whole of the second chunk; the rest move down across chunks.
  std::vector<SlotIndex> new_slot(2 * n, kDeadSlot);
  std::vector<size_t> survivors;
  for (size_t r = 0; r < n; ++r) {
    if (r % 3 == 0 || (r >= per_chunk && r < 2 * per_chunk)) continue;
    new_slot[2 * r] = static_cast<SlotIndex>(survivors.size());
    survivors.push_back(r);
  }
  block.Compact(new_slot);
  ASSERT_EQ(block.rows(), survivors.size());
  std::vector<float> scores(survivors.size(), 0.f);
  block.AddDots(query.data(), 0, block.rows(), scores.data());
  for (size_t i = 0; i < survivors.size(); ++i) {
    EXPECT_EQ(block.slot(i), i);
    std::vector<float> back(kK);
    block.CopyRow(i, back.data());
    ASSERT_EQ(back, stored[survivors[i]]) << "survivor " << i;
    ASSERT_NEAR(scores[i], ReferenceDot(stored[survivors[i]], query), 1e-4);
  }
  EXPECT_LE(block.memory_bytes(), (survivors.size() + per_chunk) * block.row_bytes() + 2 * n * sizeof(SlotIndex) + 4096);

  // Appends continue after the survivors; everything compacted away leaves an empty block.
  block.ReserveOneMore();
  block.Append(static_cast<SlotIndex>(survivors.size()), RowValues(7).data());
  EXPECT_EQ(block.rows(), survivors.size() + 1);
  block.Compact(std::vector<SlotIndex>(survivors.size() + 1, kDeadSlot));
  EXPECT_EQ(block.rows(), 0u);
  EXPECT_LE(block.memory_bytes(), per_chunk * block.row_bytes() + 2 * n * sizeof(SlotIndex) + 4096);
}

INSTANTIATE_TEST_SUITE_P(Precision, WordBlockTest, ::testing::Values(false, true),
                         [](const ::testing::TestParamInfo<bool>& p) { return p.param ? "Half" : "Float"; });

}  // namespace
}  // namespace vpr
