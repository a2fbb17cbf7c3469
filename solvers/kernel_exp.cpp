#include "solvers/kernel_exp.h"

#include <cmath>
#include <cstdint>
#include <cstring>

#include "solvers/kernel_isa.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define IDLEARN_KERNEL_EXP_AVX2 1
#endif

namespace idlearn {
namespace {

// exp(x) = 2^k exp(r), k = round(x / ln 2), r = x - k ln 2 in [-ln 2 / 2, ln 2 / 2] (Cody-Waite: ln 2 split
// so that k * kLn2High is exact), exp(r) by its Taylor polynomial of degree 13 (truncation < 1e-17),
// evaluated as 1 + r (1 + r (1/2 + r (1/6 + r q(r)))) with the degree-9 tail q by Estrin's scheme: short
// dependency chains (several lanes overlap) and the last, accuracy-setting steps in Horner form.
constexpr double kLog2E = 1.4426950408889634074;
constexpr double kLn2High = 6.93147180369123816490e-01;  // 0x3fe62e42fee00000
constexpr double kLn2Low = 1.90821492927058770002e-10;
constexpr double kShifter = 6755399441055744.0;  // 1.5 * 2^52: x + kShifter rounds x to an integer
constexpr double kC[14] = {1.0,
                           1.0,
                           1.0 / 2.0,
                           1.0 / 6.0,
                           1.0 / 24.0,
                           1.0 / 120.0,
                           1.0 / 720.0,
                           1.0 / 5040.0,
                           1.0 / 40320.0,
                           1.0 / 362880.0,
                           1.0 / 3628800.0,
                           1.0 / 39916800.0,
                           1.0 / 479001600.0,
                           1.0 / 6227020800.0};

inline double ScalarKernelExp(double x) {
  if (x < kKernelExpFlushExponent) return 0.0;
  if (!(x <= 0.0)) return std::exp(x);  // positive or NaN
  const double shifted = x * kLog2E + kShifter;
  const double k = shifted - kShifter;
  const double r = (x - k * kLn2High) - k * kLn2Low;
  const double r2 = r * r;
  const double r4 = r2 * r2;
  const double r8 = r4 * r4;
  const double e0 = kC[4] + kC[5] * r, e1 = kC[6] + kC[7] * r, e2 = kC[8] + kC[9] * r, e3 = kC[10] + kC[11] * r;
  const double e4 = kC[12] + kC[13] * r;
  const double q = ((e0 + e1 * r2) + (e2 + e3 * r2) * r4) + e4 * r8;
  const double p = (((q * r + kC[3]) * r + kC[2]) * r + kC[1]) * r + kC[0];
  std::uint64_t bits;
  std::memcpy(&bits, &shifted, sizeof bits);
  bits = (bits + 1023u) << 52;  // 2^k: the low bits of `shifted` hold k
  double scale;
  std::memcpy(&scale, &bits, sizeof scale);
  return p * scale;
}

#if defined(__SSE2__)
/// Two lanes of ScalarKernelExp with the same operations (same bits) for exponents in
/// [kKernelExpFlushExponent, 0]; the caller fixes other lanes.
inline __m128d PacketKernelExp(__m128d x) {
  const __m128d shifter = _mm_set1_pd(kShifter);
  const __m128d shifted = _mm_add_pd(_mm_mul_pd(x, _mm_set1_pd(kLog2E)), shifter);
  const __m128d k = _mm_sub_pd(shifted, shifter);
  const __m128d r =
      _mm_sub_pd(_mm_sub_pd(x, _mm_mul_pd(k, _mm_set1_pd(kLn2High))), _mm_mul_pd(k, _mm_set1_pd(kLn2Low)));
  const __m128d r2 = _mm_mul_pd(r, r);
  const __m128d r4 = _mm_mul_pd(r2, r2);
  const __m128d r8 = _mm_mul_pd(r4, r4);
  const auto madd = [](__m128d a, __m128d b, __m128d c) { return _mm_add_pd(_mm_mul_pd(a, b), c); };
  const auto pair = [&r](int i) { return _mm_add_pd(_mm_set1_pd(kC[i]), _mm_mul_pd(_mm_set1_pd(kC[i + 1]), r)); };
  const __m128d e0 = pair(4), e1 = pair(6), e2 = pair(8), e3 = pair(10), e4 = pair(12);
  const __m128d q =
      _mm_add_pd(_mm_add_pd(_mm_add_pd(e0, _mm_mul_pd(e1, r2)), _mm_mul_pd(_mm_add_pd(e2, _mm_mul_pd(e3, r2)), r4)),
                 _mm_mul_pd(e4, r8));
  __m128d p = madd(q, r, _mm_set1_pd(kC[3]));
  p = madd(p, r, _mm_set1_pd(kC[2]));
  p = madd(p, r, _mm_set1_pd(kC[1]));
  p = madd(p, r, _mm_set1_pd(kC[0]));
  const __m128i bits = _mm_slli_epi64(_mm_add_epi64(_mm_castpd_si128(shifted), _mm_set1_epi64x(1023)), 52);
  const __m128d result = _mm_mul_pd(p, _mm_castsi128_pd(bits));
  return _mm_andnot_pd(_mm_cmplt_pd(x, _mm_set1_pd(kKernelExpFlushExponent)), result);  // flush to 0
}
#endif

#if defined(IDLEARN_KERNEL_EXP_AVX2)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"  // 32-byte vectors between avx2 functions: always inlined
/// kC[i] + kC[i + 1] r, four lanes.
__attribute__((target("avx2"), always_inline)) inline __m256d PairKernelExp4(int i, __m256d r) {
  return _mm256_add_pd(_mm256_set1_pd(kC[i]), _mm256_mul_pd(_mm256_set1_pd(kC[i + 1]), r));
}

/// Four lanes of PacketKernelExp: the same operations (target "avx2" enables no FMA), so the same bits.
__attribute__((target("avx2"), always_inline)) inline __m256d PacketKernelExp4(__m256d x) {
  const __m256d shifter = _mm256_set1_pd(kShifter);
  const __m256d shifted = _mm256_add_pd(_mm256_mul_pd(x, _mm256_set1_pd(kLog2E)), shifter);
  const __m256d k = _mm256_sub_pd(shifted, shifter);
  const __m256d r = _mm256_sub_pd(_mm256_sub_pd(x, _mm256_mul_pd(k, _mm256_set1_pd(kLn2High))),
                                  _mm256_mul_pd(k, _mm256_set1_pd(kLn2Low)));
  const __m256d r2 = _mm256_mul_pd(r, r);
  const __m256d r4 = _mm256_mul_pd(r2, r2);
  const __m256d r8 = _mm256_mul_pd(r4, r4);
  const __m256d e0 = PairKernelExp4(4, r), e1 = PairKernelExp4(6, r), e2 = PairKernelExp4(8, r);
  const __m256d e3 = PairKernelExp4(10, r), e4 = PairKernelExp4(12, r);
  const __m256d q = _mm256_add_pd(_mm256_add_pd(_mm256_add_pd(e0, _mm256_mul_pd(e1, r2)),
                                                _mm256_mul_pd(_mm256_add_pd(e2, _mm256_mul_pd(e3, r2)), r4)),
                                  _mm256_mul_pd(e4, r8));
  __m256d p = _mm256_add_pd(_mm256_mul_pd(q, r), _mm256_set1_pd(kC[3]));
  p = _mm256_add_pd(_mm256_mul_pd(p, r), _mm256_set1_pd(kC[2]));
  p = _mm256_add_pd(_mm256_mul_pd(p, r), _mm256_set1_pd(kC[1]));
  p = _mm256_add_pd(_mm256_mul_pd(p, r), _mm256_set1_pd(kC[0]));
  const __m256i bits = _mm256_slli_epi64(_mm256_add_epi64(_mm256_castpd_si256(shifted), _mm256_set1_epi64x(1023)), 52);
  const __m256d result = _mm256_mul_pd(p, _mm256_castsi256_pd(bits));
  const __m256d flushed = _mm256_cmp_pd(x, _mm256_set1_pd(kKernelExpFlushExponent), _CMP_LT_OS);
  return _mm256_andnot_pd(flushed, result);  // flush to 0
}

/// The array form eight (then four) at a time; lanes with positive or NaN exponents take ScalarKernelExp.
__attribute__((target("avx2"))) void KernelExpAvx2(const double* x, double* out, int n) {
  int i = 0;
  const __m256d zero = _mm256_setzero_pd();
  for (; i + 8 <= n; i += 8) {
    const __m256d a = _mm256_loadu_pd(x + i);
    const __m256d b = _mm256_loadu_pd(x + i + 4);
    if (_mm256_movemask_pd(_mm256_or_pd(_mm256_cmp_pd(a, zero, _CMP_NLE_US), _mm256_cmp_pd(b, zero, _CMP_NLE_US))) !=
        0) {
      for (int m = i; m < i + 8; ++m) out[m] = ScalarKernelExp(x[m]);
      continue;
    }
    _mm256_storeu_pd(out + i, PacketKernelExp4(a));
    _mm256_storeu_pd(out + i + 4, PacketKernelExp4(b));
  }
  for (; i + 4 <= n; i += 4) {
    const __m256d a = _mm256_loadu_pd(x + i);
    if (_mm256_movemask_pd(_mm256_cmp_pd(a, zero, _CMP_NLE_US)) != 0) {
      for (int m = i; m < i + 4; ++m) out[m] = ScalarKernelExp(x[m]);
      continue;
    }
    _mm256_storeu_pd(out + i, PacketKernelExp4(a));
  }
  for (; i < n; ++i) out[i] = ScalarKernelExp(x[i]);
}
#pragma GCC diagnostic pop
#endif

}  // namespace

double KernelExp(double x) { return ScalarKernelExp(x); }

void KernelExp(const double* x, double* out, int n, KernelIsa isa) {
#if defined(IDLEARN_KERNEL_EXP_AVX2)
  if (UseAvx2(isa)) {
    KernelExpAvx2(x, out, n);
    return;
  }
#else
  (void)isa;
#endif
  int i = 0;
#if defined(__SSE2__)
  const __m128d zero = _mm_setzero_pd();
  for (; i + 4 <= n; i += 4) {
    const __m128d a = _mm_loadu_pd(x + i);
    const __m128d b = _mm_loadu_pd(x + i + 2);
    // Positive or NaN exponents (not from squared distances) take std::exp, read before `out` (maybe `x`)
    // is written.
    if (_mm_movemask_pd(_mm_or_pd(_mm_cmpnle_pd(a, zero), _mm_cmpnle_pd(b, zero))) != 0) {
      for (int m = i; m < i + 4; ++m) out[m] = ScalarKernelExp(x[m]);
      continue;
    }
    _mm_storeu_pd(out + i, PacketKernelExp(a));
    _mm_storeu_pd(out + i + 2, PacketKernelExp(b));
  }
#endif
  for (; i < n; ++i) out[i] = ScalarKernelExp(x[i]);
}

}  // namespace idlearn
