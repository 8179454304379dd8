// IEEE 754 binary16 ("half") storage for reference rows (DatabaseOptions::half_precision): floats are
// rounded to nearest-even on the way in and widened exactly on the way out, with the CPU's AVX-512 /
// F16C conversion instructions where the build has them and a bit-exact software route otherwise.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

#if defined(__F16C__) || defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace vpr {

using Half = uint16_t;  // the raw binary16 bits

// Largest finite half: a float beyond it (in magnitude) would become infinite.
constexpr float kMaxHalf = 65504.f;

// Exact widening of one half (software route; the conversions below use the CPU when they can).
inline float HalfToFloatScalar(Half h) {
  const uint32_t sign = static_cast<uint32_t>(h & 0x8000u) << 16;
  uint32_t exponent = (h >> 10) & 0x1fu;
  uint32_t mantissa = h & 0x3ffu;
  uint32_t bits;
  if (exponent == 0x1f) {
    bits = sign | 0x7f800000u | (mantissa << 13);  // inf / nan
  } else if (exponent != 0) {
    bits = sign | ((exponent + 112) << 23) | (mantissa << 13);
  } else if (mantissa == 0) {
    bits = sign;  // +-0
  } else {        // subnormal half: normalise
    exponent = 113;
    while ((mantissa & 0x400u) == 0) {
      mantissa <<= 1;
      --exponent;
    }
    bits = sign | (exponent << 23) | ((mantissa & 0x3ffu) << 13);
  }
  float f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

// Round-to-nearest-even narrowing of one float (software route).
Half FloatToHalfScalar(float f);

// out[i] = half(in[i]) for n values, rounding to nearest even.
void FloatsToHalves(const float* in, size_t n, Half* out);
// out[i] = float(in[i]) for n values (exact).
void HalvesToFloats(const Half* in, size_t n, float* out);

// Widens 32 consecutive halves into `out` (the dot-product kernel's step: kept inline).
inline void Widen32(const Half* in, float* out) {
// (The 512-bit form is ~4x faster here than F16C's 256-bit one; GCC 12 raises a false
// -Wmaybe-uninitialized inside its own _mm512_cvtph_ps, silenced for word_block.cc in CMake.)
#if defined(__AVX512F__)
  _mm512_storeu_ps(out, _mm512_cvtph_ps(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(in))));
  _mm512_storeu_ps(out + 16, _mm512_cvtph_ps(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(in + 16))));
#elif defined(__F16C__)
  for (int i = 0; i < 32; i += 8)
    _mm256_storeu_ps(out + i, _mm256_cvtph_ps(_mm_loadu_si128(reinterpret_cast<const __m128i*>(in + i))));
#else
  for (int i = 0; i < 32; ++i) out[i] = HalfToFloatScalar(in[i]);
#endif
}

}  // namespace vpr
