// The fixed-order dot product (common/vlad/fixed_order_dot.h): its order written out the long way
// (lane by lane, then the pairwise tree, then the tail), exact on integers, and close to a double dot.
// Compared bit for bit only where every product is exact: whether a * b + c is fused into one rounding
// is the compiler's choice (-ffp-contract, -march); the same source compiled the same way, as Score and
// the database's RowDot are, rounds the same.
#include "vlad/fixed_order_dot.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace vpr {
namespace {

// The documented order, one operation at a time: lane l sums a[k] * b[k] for k = l, l + 32, ...;
// then lanes l and l + 16 are added, then l and l + 8, 4, 2, 1; then the tail k >= 32 * (K / 32).
float DocumentedOrder(const std::vector<float>& a, const std::vector<float>& b) {
  const int K = static_cast<int>(a.size());
  const int full = K / 32 * 32;
  float lane[32];
  for (int l = 0; l < 32; ++l) {
    lane[l] = 0.f;
    for (int k = l; k < full; k += 32) lane[l] = lane[l] + a[k] * b[k];
  }
  for (int width = 16; width >= 1; width /= 2)
    for (int l = 0; l < width; ++l) lane[l] = lane[l] + lane[l + width];
  float sum = lane[0];
  for (int k = full; k < K; ++k) sum = sum + a[k] * b[k];
  return sum;
}

TEST(FixedOrderDot, IntegersAreExact) {
  // a = 1..70, b = 1: the sum 70 * 71 / 2 = 2485, exact in float in any order.
  std::vector<float> a(70), b(70, 1.f);
  for (int k = 0; k < 70; ++k) a[k] = static_cast<float>(k + 1);
  EXPECT_EQ(FixedOrderDot(a.data(), b.data(), 70), 2485.f);
  EXPECT_EQ(FixedOrderDot(a.data(), b.data(), 0), 0.f);
  EXPECT_EQ(FixedOrderDot(a.data(), b.data(), 3), 6.f);  // tail only
}

TEST(FixedOrderDot, OrderMattersAndIsTheDocumentedOne) {
  // 1e8 at k = 0, then ones at k = 1..32 (float spacing near 1e8 is 8). In order every 1 is lost: 1e8.
  // Fixed order: lane 0 = 1e8, lanes 1..31 = 1. Tree: 1e8 + 1 -> 1e8 (lanes 1..15 become 2); 1e8 + 2 ->
  // 1e8 (lanes 1..7: 4); 1e8 + 4 -> 1e8 (a tie, to even; lanes 1..3: 8); 1e8 + 8 = 100000008 (lane 1:
  // 16); + 16 = 100000024. Tail: + a[32] = 1 -> 100000024.
  std::vector<float> a(40, 0.f), b(40, 1.f);
  a[0] = 1e8f;
  for (int k = 1; k <= 32; ++k) a[k] = 1.f;
  float in_order = 0.f;
  for (int k = 0; k < 40; ++k) in_order += a[k] * b[k];
  EXPECT_EQ(in_order, 1e8f);
  EXPECT_EQ(FixedOrderDot(a.data(), b.data(), 40), DocumentedOrder(a, b));
  EXPECT_EQ(FixedOrderDot(a.data(), b.data(), 40), 100000024.f);
}

TEST(FixedOrderDot, RandomRowsFollowTheDocumentedOrderBitForBit) {
  // b holds signed powers of two, so every product a[k] * b[k] is exact and only the order of the
  // (inexact) additions decides the result, whether or not the compiler fuses multiply and add.
  std::mt19937 rng(29);
  std::normal_distribution<float> g(0.f, 1.f);
  std::uniform_int_distribution<int> exponent(-3, 3), sign(0, 1);
  for (int K : {1, 31, 32, 33, 64, 100, 384, 512}) {
    std::vector<float> a(K), b(K);
    for (float& x : a) x = g(rng);
    for (float& x : b) x = std::ldexp(sign(rng) ? 1.f : -1.f, exponent(rng));
    double exact = 0.0, scale = 0.0;
    for (int k = 0; k < K; ++k) exact += static_cast<double>(a[k]) * b[k], scale += std::fabs(static_cast<double>(a[k]) * b[k]);
    const float got = FixedOrderDot(a.data(), b.data(), K);
    EXPECT_EQ(got, DocumentedOrder(a, b)) << "K=" << K;
    EXPECT_NEAR(got, exact, 1e-6 * scale + 1e-7) << "K=" << K;
  }
}

}  // namespace
}  // namespace vpr
