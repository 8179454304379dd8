// DatabaseOptions::half_precision: binary16 conversion (checked against hand values and GCC's own
// _Float16), scores within the rows' rounding of the float store, top-k equal where gaps exceed it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "db/db_test_support.h"
#include "db/half_float.h"
#include "db/reference_database.h"
#include "util/check.h"

namespace vpr {
namespace {

using testing::DenseDot;
using testing::RandomDescriptor;
using testing::TopK;

// The compiler's conversion, an independent route (GCC >= 12 on x86-64 rounds to nearest even).
Half CompilerHalf(float f) {
  const _Float16 h = static_cast<_Float16>(f);
  Half bits;
  std::memcpy(&bits, &h, sizeof bits);
  return bits;
}

TEST(HalfFloat, HandValues) {
  EXPECT_EQ(FloatToHalfScalar(1.f), 0x3c00);
  EXPECT_EQ(FloatToHalfScalar(-2.f), 0xc000);
  EXPECT_EQ(FloatToHalfScalar(65504.f), 0x7bff);                   // largest finite
  EXPECT_EQ(FloatToHalfScalar(65520.f), 0x7c00);                   // halfway to 2^16: rounds to even = inf
  EXPECT_EQ(FloatToHalfScalar(1.f + std::ldexp(1.f, -11)), 0x3c00);  // tie between 1 and 1+2^-10: even
  EXPECT_EQ(FloatToHalfScalar(1.f + 3 * std::ldexp(1.f, -11)), 0x3c02);  // tie: rounds up to even
  EXPECT_EQ(FloatToHalfScalar(std::ldexp(1.f, -24)), 0x0001);      // smallest subnormal
  EXPECT_EQ(FloatToHalfScalar(std::ldexp(1.f, -25)), 0x0000);      // half of it: tie to even zero
  EXPECT_EQ(FloatToHalfScalar(std::ldexp(1.5f, -25)), 0x0001);
  EXPECT_EQ(HalfToFloatScalar(0x3555), 0.333251953125f);           // 1365/4096
  EXPECT_EQ(HalfToFloatScalar(0x0001), std::ldexp(1.f, -24));
  EXPECT_EQ(HalfToFloatScalar(0x8000), -0.f);
}

TEST(HalfFloat, AgreesWithCompilerAndRoundTripsEveryHalf) {
  std::mt19937 rng(7);
  std::vector<float> values;
  for (int e = -28; e <= 16; ++e)
    for (int i = 0; i < 200; ++i)
      values.push_back(std::ldexp(std::uniform_real_distribution<float>(-2.f, 2.f)(rng), e));
  std::vector<Half> vector_route(values.size());
  FloatsToHalves(values.data(), values.size(), vector_route.data());  // the F16C route where built with it
  for (size_t i = 0; i < values.size(); ++i) {
    ASSERT_EQ(FloatToHalfScalar(values[i]), CompilerHalf(values[i])) << values[i];
    ASSERT_EQ(vector_route[i], CompilerHalf(values[i])) << values[i];
  }
  for (uint32_t h = 0; h < 0x10000; ++h) {
    if ((h & 0x7c00) == 0x7c00 && (h & 0x3ff)) continue;  // NaN payloads
    const float f = HalfToFloatScalar(static_cast<Half>(h));
    const Half bits = static_cast<Half>(h);
    _Float16 compiler;
    std::memcpy(&compiler, &bits, sizeof compiler);
    ASSERT_EQ(f, static_cast<float>(compiler)) << h;
    ASSERT_EQ(FloatToHalfScalar(f), h);
  }
}

std::unique_ptr<ReferenceDatabase> Store(bool half, int V, int K) {
  DatabaseOptions o;
  o.vocabulary_id = "v";
  o.V = V;
  o.K = K;
  o.threads = 1;
  o.half_precision = half;
  return CreateDatabase(o);
}

// |half score - float score| can be: each stored value moves by at most half an ulp of binary16
// (2^-11 relative, 2^-25 absolute below the normal range), plus both stores' float summation error
// (fixed-order sums of depth < 64 here: 64 * 2^-24 * sum |q r| each).
double HalfBound(const VladDescriptor& q, const VladDescriptor& r) {
  double sum_abs = 0.0;
  DenseDot(q, r, &sum_abs);
  double q_abs = 0.0;
  for (float v : q.values) q_abs += std::fabs(v);
  return sum_abs * std::ldexp(1.0, -11) + q_abs * std::ldexp(1.0, -25) + 2 * 64 * std::ldexp(1.0, -24) * sum_abs;
}

TEST(HalfPrecisionStore, ScoresWithinRoundingOfFloatAndStoresRoundedValues) {
  const int V = 32, K = 64;
  std::mt19937 rng(11);
  auto full = Store(false, V, K), half = Store(true, V, K);
  std::vector<VladDescriptor> refs;
  for (int i = 0; i < 60; ++i) {
    refs.push_back(RandomDescriptor(rng, V, K, 1 + i % 12));
    full->Add({}, refs.back());
    half->Add({}, refs.back());
  }
  VladDescriptor stored;
  ASSERT_TRUE(half->GetDescriptor(7, &stored));
  for (size_t i = 0; i < stored.values.size(); ++i)
    ASSERT_EQ(stored.values[i], static_cast<float>(static_cast<_Float16>(refs[6].values[i])));
  int differ = 0;
  for (int t = 0; t < 10; ++t) {
    const VladDescriptor q = RandomDescriptor(rng, V, K, 10);
    const auto a = full->Search(q, TopK(60)), b = half->Search(q, TopK(60));
    std::vector<float> fs(61), hs(61);
    for (const Match& m : a) fs[m.id] = m.score;
    for (const Match& m : b) hs[m.id] = m.score;
    for (int id = 1; id <= 60; ++id) {
      EXPECT_LE(std::fabs(hs[id] - fs[id]), HalfBound(q, refs[id - 1])) << id;
      differ += hs[id] != fs[id];
    }
  }
  EXPECT_GT(differ, 0);  // the half store really rounds (else the bound check proves nothing)
}

TEST(HalfPrecisionStore, TopKEqualWhereGapsExceedTheBound) {
  const int V = 64, K = 48;
  std::mt19937 rng(5);
  auto full = Store(false, V, K), half = Store(true, V, K);
  std::vector<VladDescriptor> refs;
  for (int i = 0; i < 300; ++i) {
    refs.push_back(RandomDescriptor(rng, V, K, 12));
    full->Add({}, refs.back());
    half->Add({}, refs.back());
  }
  int checked = 0;
  for (int t = 0; t < 20; ++t) {
    const VladDescriptor q = RandomDescriptor(rng, V, K, 12);
    std::vector<std::pair<double, int>> exact;
    double bound = 0.0;
    for (int r = 0; r < 300; ++r) {
      exact.emplace_back(DenseDot(q, refs[r]), r + 1);
      bound = std::max(bound, HalfBound(q, refs[r]));
    }
    std::sort(exact.rbegin(), exact.rend());
    const auto a = full->Search(q, TopK(10)), b = half->Search(q, TopK(10));
    for (int i = 0; i < 10; ++i) {
      const bool above = i == 0 || exact[i - 1].first - exact[i].first > 2 * bound;
      const bool below = exact[i].first - exact[i + 1].first > 2 * bound;
      if (!above || !below) continue;  // a near tie may reorder: not a precision failure
      EXPECT_EQ(a[i].id, static_cast<ReferenceId>(exact[i].second));
      EXPECT_EQ(b[i].id, static_cast<ReferenceId>(exact[i].second));
      ++checked;
    }
  }
  EXPECT_GT(checked, 50);  // most ranks are separated by more than the bound
}

TEST(HalfPrecisionStore, RefusesValuesBeyondHalfRange) {
  VladDescriptor d;
  d.V = 4;
  d.K = 2;
  d.words = {1};
  d.values = {70000.f, 1.f};
  EXPECT_THROW(Store(true, 4, 2)->Add({}, d), Error);
  EXPECT_NO_THROW(Store(false, 4, 2)->Add({}, d));
}

}  // namespace
}  // namespace vpr
