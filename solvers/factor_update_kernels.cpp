#include "solvers/factor_update_kernels.h"

#include <Eigen/Core>

#if defined(__SSE2__)
#include <emmintrin.h>
#include <xmmintrin.h>
#endif
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define IDLEARN_FACTOR_KERNELS_AVX2 1
#endif

namespace idlearn {
namespace {

/// The sweep's scalar step for entry i (the tail of the vector loops and the path without SSE2).
template <bool kForward>
inline void RotateEntry(double* column, double* w, double* d, double* forward, double forward_pivot, std::ptrdiff_t i,
                        const PlaneRotation& update, const PlaneRotation& downdate) {
  const double after_update = (column[i] + update.sin * w[i]) * update.inverse_cos;
  w[i] = update.cos * w[i] - update.sin * after_update;
  const double after_downdate = (after_update - downdate.sin * d[i]) * downdate.inverse_cos;
  d[i] = downdate.cos * d[i] - downdate.sin * after_downdate;
  column[i] = after_downdate;
  if (kForward) forward[i] -= forward_pivot * after_downdate;
}

template <bool kForward>
void RotateBaseline(double* column, double* w, double* d, double* forward, double forward_pivot, std::ptrdiff_t count,
                    const PlaneRotation& update, const PlaneRotation& downdate, const double* next) {
  std::ptrdiff_t i = 0;
#if defined(__SSE2__)
  const __m128d cu = _mm_set1_pd(update.cos), su = _mm_set1_pd(update.sin), icu = _mm_set1_pd(update.inverse_cos);
  const __m128d cd = _mm_set1_pd(downdate.cos), sd = _mm_set1_pd(downdate.sin), icd = _mm_set1_pd(downdate.inverse_cos);
  const __m128d fp = _mm_set1_pd(forward_pivot);
  for (; i + 2 <= count; i += 2) {
    if (next != nullptr && (i & 7) == 0) _mm_prefetch(reinterpret_cast<const char*>(next + i), _MM_HINT_T0);
    const __m128d wi = _mm_loadu_pd(w + i);
    const __m128d di = _mm_loadu_pd(d + i);
    const __m128d after_update = _mm_mul_pd(_mm_add_pd(_mm_loadu_pd(column + i), _mm_mul_pd(su, wi)), icu);
    _mm_storeu_pd(w + i, _mm_sub_pd(_mm_mul_pd(cu, wi), _mm_mul_pd(su, after_update)));
    const __m128d after_downdate = _mm_mul_pd(_mm_sub_pd(after_update, _mm_mul_pd(sd, di)), icd);
    _mm_storeu_pd(d + i, _mm_sub_pd(_mm_mul_pd(cd, di), _mm_mul_pd(sd, after_downdate)));
    _mm_storeu_pd(column + i, after_downdate);
    if (kForward) _mm_storeu_pd(forward + i, _mm_sub_pd(_mm_loadu_pd(forward + i), _mm_mul_pd(fp, after_downdate)));
  }
#endif
  for (; i < count; ++i) RotateEntry<kForward>(column, w, d, forward, forward_pivot, i, update, downdate);
}

/// Rows [first, last) of SubtractTwoProducts, one row at a time (Eigen's scalar tail).
void SubtractTwoProductsRows(const double* a, std::ptrdiff_t stride, std::ptrdiff_t first, std::ptrdiff_t last,
                             std::ptrdiff_t j0, std::ptrdiff_t j1, const double* x, const double* y, double* u,
                             double* v) {
  for (std::ptrdiff_t i = first; i < last; ++i) {
    double cx = 0.0, cy = 0.0;
    for (std::ptrdiff_t j = j0; j < j1; ++j) {
      const double aij = a[i + j * stride];
      cx += aij * x[j];
      cy += aij * y[j];
    }
    u[i] -= cx;
    v[i] -= cy;
  }
}

std::ptrdiff_t BlockColumns(std::ptrdiff_t stride, std::ptrdiff_t cols) {
  return cols < 128 ? cols : (stride * static_cast<std::ptrdiff_t>(sizeof(double)) < 32000 ? 16 : 4);
}

void SubtractTwoProductsBaseline(const double* a, std::ptrdiff_t stride, std::ptrdiff_t rows, std::ptrdiff_t cols,
                                 const double* x, const double* y, double* u, double* v) {
  const std::ptrdiff_t block = BlockColumns(stride, cols);
  for (std::ptrdiff_t j0 = 0; j0 < cols; j0 += block) {
    const std::ptrdiff_t j1 = j0 + block < cols ? j0 + block : cols;
    std::ptrdiff_t i = 0;
#if defined(__SSE2__)
    for (; i + 4 <= rows; i += 4) {
      __m128d cx0 = _mm_setzero_pd(), cx1 = _mm_setzero_pd(), cy0 = _mm_setzero_pd(), cy1 = _mm_setzero_pd();
      for (std::ptrdiff_t j = j0; j < j1; ++j) {
        const double* aj = a + i + j * stride;
        if ((i & 7) == 0 && j + block < cols) {
          _mm_prefetch(reinterpret_cast<const char*>(aj + block * stride), _MM_HINT_T0);
        }
        const __m128d bx = _mm_set1_pd(x[j]), by = _mm_set1_pd(y[j]);
        const __m128d a0 = _mm_loadu_pd(aj), a1 = _mm_loadu_pd(aj + 2);
        cx0 = _mm_add_pd(_mm_mul_pd(a0, bx), cx0);
        cx1 = _mm_add_pd(_mm_mul_pd(a1, bx), cx1);
        cy0 = _mm_add_pd(_mm_mul_pd(a0, by), cy0);
        cy1 = _mm_add_pd(_mm_mul_pd(a1, by), cy1);
      }
      _mm_storeu_pd(u + i, _mm_sub_pd(_mm_loadu_pd(u + i), cx0));
      _mm_storeu_pd(u + i + 2, _mm_sub_pd(_mm_loadu_pd(u + i + 2), cx1));
      _mm_storeu_pd(v + i, _mm_sub_pd(_mm_loadu_pd(v + i), cy0));
      _mm_storeu_pd(v + i + 2, _mm_sub_pd(_mm_loadu_pd(v + i + 2), cy1));
    }
#endif
    SubtractTwoProductsRows(a, stride, i, rows, j0, j1, x, y, u, v);
  }
}

constexpr std::ptrdiff_t kPanel = 8;  // EIGEN_TUNE_TRIANGULAR_PANEL_WIDTH

/// res[i] -= sum_j a(i, j) x[j] over j < cols (<= kPanel, summed from j = 0) for rows i < rows, prefetching the
/// same rows of the columns `ahead` doubles further on (Eigen's product below a panel of a triangular solve).
void SubtractPanelProductBaseline(const double* a, std::ptrdiff_t stride, std::ptrdiff_t rows, std::ptrdiff_t cols,
                                  const double* x, double* res, std::ptrdiff_t ahead) {
  std::ptrdiff_t i = 0;
#if defined(__SSE2__)
  for (; i + 8 <= rows; i += 8) {
    __m128d c0 = _mm_setzero_pd(), c1 = c0, c2 = c0, c3 = c0;
    for (std::ptrdiff_t j = 0; j < cols; ++j) {
      const double* aj = a + i + j * stride;
      _mm_prefetch(reinterpret_cast<const char*>(aj + ahead), _MM_HINT_T0);
      const __m128d b = _mm_set1_pd(x[j]);
      c0 = _mm_add_pd(_mm_mul_pd(_mm_loadu_pd(aj), b), c0);
      c1 = _mm_add_pd(_mm_mul_pd(_mm_loadu_pd(aj + 2), b), c1);
      c2 = _mm_add_pd(_mm_mul_pd(_mm_loadu_pd(aj + 4), b), c2);
      c3 = _mm_add_pd(_mm_mul_pd(_mm_loadu_pd(aj + 6), b), c3);
    }
    _mm_storeu_pd(res + i, _mm_sub_pd(_mm_loadu_pd(res + i), c0));
    _mm_storeu_pd(res + i + 2, _mm_sub_pd(_mm_loadu_pd(res + i + 2), c1));
    _mm_storeu_pd(res + i + 4, _mm_sub_pd(_mm_loadu_pd(res + i + 4), c2));
    _mm_storeu_pd(res + i + 6, _mm_sub_pd(_mm_loadu_pd(res + i + 6), c3));
  }
#endif
  for (; i < rows; ++i) {
    double c = 0.0;
    for (std::ptrdiff_t j = 0; j < cols; ++j) c += a[i + j * stride] * x[j];
    res[i] -= c;
  }
}

#if defined(IDLEARN_FACTOR_KERNELS_AVX2)
__attribute__((target("avx2"))) void SubtractPanelProductAvx2(const double* a, std::ptrdiff_t stride,
                                                              std::ptrdiff_t rows, std::ptrdiff_t cols, const double* x,
                                                              double* res, std::ptrdiff_t ahead) {
  std::ptrdiff_t i = 0;
  for (; i + 8 <= rows; i += 8) {
    __m256d c0 = _mm256_setzero_pd(), c1 = c0;
    for (std::ptrdiff_t j = 0; j < cols; ++j) {
      const double* aj = a + i + j * stride;
      _mm_prefetch(reinterpret_cast<const char*>(aj + ahead), _MM_HINT_T0);
      const __m256d b = _mm256_set1_pd(x[j]);
      c0 = _mm256_add_pd(_mm256_mul_pd(_mm256_loadu_pd(aj), b), c0);
      c1 = _mm256_add_pd(_mm256_mul_pd(_mm256_loadu_pd(aj + 4), b), c1);
    }
    _mm256_storeu_pd(res + i, _mm256_sub_pd(_mm256_loadu_pd(res + i), c0));
    _mm256_storeu_pd(res + i + 4, _mm256_sub_pd(_mm256_loadu_pd(res + i + 4), c1));
  }
  for (; i < rows; ++i) {
    double c = 0.0;
    for (std::ptrdiff_t j = 0; j < cols; ++j) c += a[i + j * stride] * x[j];
    res[i] -= c;
  }
}

/// Four entries of the sweep's step (RotateEntry) at once.
template <bool kForward>
__attribute__((target("avx2"), always_inline)) inline void RotateFourAvx2(double* column, double* w, double* d,
                                                                          double* forward, __m256d cu, __m256d su,
                                                                          __m256d icu, __m256d cd, __m256d sd,
                                                                          __m256d icd, __m256d fp) {
  const __m256d wi = _mm256_loadu_pd(w);
  const __m256d di = _mm256_loadu_pd(d);
  const __m256d after_update = _mm256_mul_pd(_mm256_add_pd(_mm256_loadu_pd(column), _mm256_mul_pd(su, wi)), icu);
  _mm256_storeu_pd(w, _mm256_sub_pd(_mm256_mul_pd(cu, wi), _mm256_mul_pd(su, after_update)));
  const __m256d after_downdate = _mm256_mul_pd(_mm256_sub_pd(after_update, _mm256_mul_pd(sd, di)), icd);
  _mm256_storeu_pd(d, _mm256_sub_pd(_mm256_mul_pd(cd, di), _mm256_mul_pd(sd, after_downdate)));
  _mm256_storeu_pd(column, after_downdate);
  if (kForward) _mm256_storeu_pd(forward, _mm256_sub_pd(_mm256_loadu_pd(forward), _mm256_mul_pd(fp, after_downdate)));
}

template <bool kForward>
__attribute__((target("avx2"))) void RotateAvx2(double* column, double* w, double* d, double* forward,
                                                double forward_pivot, std::ptrdiff_t count, const PlaneRotation& update,
                                                const PlaneRotation& downdate, const double* next) {
  std::ptrdiff_t i = 0;
  const __m256d cu = _mm256_set1_pd(update.cos), su = _mm256_set1_pd(update.sin);
  const __m256d icu = _mm256_set1_pd(update.inverse_cos);
  const __m256d cd = _mm256_set1_pd(downdate.cos), sd = _mm256_set1_pd(downdate.sin);
  const __m256d icd = _mm256_set1_pd(downdate.inverse_cos);
  const __m256d fp = _mm256_set1_pd(forward_pivot);
  const double* ahead = next != nullptr ? next : column;  // without a next column, a harmless prefetch
  for (; i + 8 <= count; i += 8) {
    _mm_prefetch(reinterpret_cast<const char*>(ahead + i), _MM_HINT_T0);
    RotateFourAvx2<kForward>(column + i, w + i, d + i, forward + i, cu, su, icu, cd, sd, icd, fp);
    RotateFourAvx2<kForward>(column + i + 4, w + i + 4, d + i + 4, forward + i + 4, cu, su, icu, cd, sd, icd, fp);
  }
  for (; i + 4 <= count; i += 4) {
    RotateFourAvx2<kForward>(column + i, w + i, d + i, forward + i, cu, su, icu, cd, sd, icd, fp);
  }
  for (; i < count; ++i) RotateEntry<kForward>(column, w, d, forward, forward_pivot, i, update, downdate);
}

__attribute__((target("avx2"))) void SubtractTwoProductsAvx2(const double* a, std::ptrdiff_t stride,
                                                             std::ptrdiff_t rows, std::ptrdiff_t cols, const double* x,
                                                             const double* y, double* u, double* v) {
  const std::ptrdiff_t block = BlockColumns(stride, cols);
  for (std::ptrdiff_t j0 = 0; j0 < cols; j0 += block) {
    const std::ptrdiff_t j1 = j0 + block < cols ? j0 + block : cols;
    std::ptrdiff_t i = 0;
    for (; i + 8 <= rows; i += 8) {
      __m256d cx0 = _mm256_setzero_pd(), cx1 = _mm256_setzero_pd();
      __m256d cy0 = _mm256_setzero_pd(), cy1 = _mm256_setzero_pd();
      for (std::ptrdiff_t j = j0; j < j1; ++j) {
        const double* aj = a + i + j * stride;
        if (j + block < cols) _mm_prefetch(reinterpret_cast<const char*>(aj + block * stride), _MM_HINT_T0);
        const __m256d bx = _mm256_set1_pd(x[j]), by = _mm256_set1_pd(y[j]);
        const __m256d a0 = _mm256_loadu_pd(aj), a1 = _mm256_loadu_pd(aj + 4);
        cx0 = _mm256_add_pd(_mm256_mul_pd(a0, bx), cx0);
        cx1 = _mm256_add_pd(_mm256_mul_pd(a1, bx), cx1);
        cy0 = _mm256_add_pd(_mm256_mul_pd(a0, by), cy0);
        cy1 = _mm256_add_pd(_mm256_mul_pd(a1, by), cy1);
      }
      _mm256_storeu_pd(u + i, _mm256_sub_pd(_mm256_loadu_pd(u + i), cx0));
      _mm256_storeu_pd(u + i + 4, _mm256_sub_pd(_mm256_loadu_pd(u + i + 4), cx1));
      _mm256_storeu_pd(v + i, _mm256_sub_pd(_mm256_loadu_pd(v + i), cy0));
      _mm256_storeu_pd(v + i + 4, _mm256_sub_pd(_mm256_loadu_pd(v + i + 4), cy1));
    }
    SubtractTwoProductsRows(a, stride, i, rows, j0, j1, x, y, u, v);
  }
}
#endif

bool UseAvx2(FactorKernelIsa isa) {
  if (isa == FactorKernelIsa::kBaseline) return false;
  return FactorKernelsUseAvx2();
}

}  // namespace

bool FactorKernelsUseAvx2() {
#if defined(IDLEARN_FACTOR_KERNELS_AVX2)
  static const bool supported = __builtin_cpu_supports("avx2");
  return supported;
#else
  return false;
#endif
}

void RotateBelowDiagonal(double* column, double* w, double* d, double* forward, double forward_pivot,
                         std::ptrdiff_t count, const PlaneRotation& update, const PlaneRotation& downdate,
                         const double* next, FactorKernelIsa isa) {
#if defined(IDLEARN_FACTOR_KERNELS_AVX2)
  if (UseAvx2(isa)) {
    if (forward != nullptr) {
      RotateAvx2<true>(column, w, d, forward, forward_pivot, count, update, downdate, next);
    } else {
      RotateAvx2<false>(column, w, d, forward, forward_pivot, count, update, downdate, next);
    }
    return;
  }
#else
  (void)isa;
#endif
  if (forward != nullptr) {
    RotateBaseline<true>(column, w, d, forward, forward_pivot, count, update, downdate, next);
  } else {
    RotateBaseline<false>(column, w, d, forward, forward_pivot, count, update, downdate, next);
  }
}

void SolveLower(const double* l, std::ptrdiff_t stride, std::ptrdiff_t n, double* x, FactorKernelIsa isa) {
  const bool avx2 = UseAvx2(isa);
  for (std::ptrdiff_t pi = 0; pi < n; pi += kPanel) {
    const std::ptrdiff_t width = n - pi < kPanel ? n - pi : kPanel;
    const std::ptrdiff_t end = pi + width;
    for (std::ptrdiff_t k = 0; k < width; ++k) {
      const std::ptrdiff_t i = pi + k;
      if (x[i] != 0.0) {
        x[i] /= l[i + i * stride];
        const double* column = l + i * stride;
        for (std::ptrdiff_t t = i + 1; t < end; ++t) x[t] -= x[i] * column[t];
      }
    }
    const std::ptrdiff_t rows = n - end;
    if (rows > 0) {
      // The next panel's columns lie kPanel columns on; the last panel prefetches its own (harmless).
      const std::ptrdiff_t ahead = end + kPanel <= n ? kPanel * stride : 0;
      const double* a = l + end + pi * stride;
#if defined(IDLEARN_FACTOR_KERNELS_AVX2)
      if (avx2) {
        SubtractPanelProductAvx2(a, stride, rows, width, x + pi, x + end, ahead);
        continue;
      }
#endif
      SubtractPanelProductBaseline(a, stride, rows, width, x + pi, x + end, ahead);
    }
  }
  (void)avx2;
}

void SolveTransposedLower(const double* l, std::ptrdiff_t stride, std::ptrdiff_t n, double* x) {
  // L^T, row-major: row i is column i of L.
  const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>, 0,
                   Eigen::OuterStride<>>
      transposed(l, n, n, Eigen::OuterStride<>(stride));
  for (std::ptrdiff_t pi = n; pi > 0; pi -= kPanel) {
    const std::ptrdiff_t width = pi < kPanel ? pi : kPanel;
    const std::ptrdiff_t solved = n - pi;
    // Rows pi - width .. pi - 1 less their products with the solved entries x[pi..n): per row two lanes (even
    // and odd offsets), summed, then the odd entry; a full panel's 8 rows side by side.
    if (solved > 0) {
      const double* solution = x + pi;
      const std::ptrdiff_t first = pi - width;
      std::ptrdiff_t i = first;
#if defined(__SSE2__)
      if (width == kPanel) {
        const double* r0 = l + first * stride + pi;
        const double *r1 = r0 + stride, *r2 = r1 + stride, *r3 = r2 + stride, *r4 = r3 + stride;
        const double *r5 = r4 + stride, *r6 = r5 + stride, *r7 = r6 + stride;
        __m128d c0 = _mm_setzero_pd(), c1 = c0, c2 = c0, c3 = c0, c4 = c0, c5 = c0, c6 = c0, c7 = c0;
        // The next panel's columns (the same rows of them), one cache line per row each 8 entries; the top
        // panel prefetches its own rows instead (harmless).
        const std::ptrdiff_t ahead = first >= kPanel ? -kPanel * stride : 0;
        std::ptrdiff_t j = 0;
        const auto accumulate = [&](std::ptrdiff_t at) {
          const __m128d b = _mm_loadu_pd(solution + at);
          c0 = _mm_add_pd(_mm_mul_pd(_mm_loadu_pd(r0 + at), b), c0);
          c1 = _mm_add_pd(_mm_mul_pd(_mm_loadu_pd(r1 + at), b), c1);
          c2 = _mm_add_pd(_mm_mul_pd(_mm_loadu_pd(r2 + at), b), c2);
          c3 = _mm_add_pd(_mm_mul_pd(_mm_loadu_pd(r3 + at), b), c3);
          c4 = _mm_add_pd(_mm_mul_pd(_mm_loadu_pd(r4 + at), b), c4);
          c5 = _mm_add_pd(_mm_mul_pd(_mm_loadu_pd(r5 + at), b), c5);
          c6 = _mm_add_pd(_mm_mul_pd(_mm_loadu_pd(r6 + at), b), c6);
          c7 = _mm_add_pd(_mm_mul_pd(_mm_loadu_pd(r7 + at), b), c7);
        };
        for (; j + 8 <= solved; j += 8) {
          _mm_prefetch(reinterpret_cast<const char*>(r0 + ahead + j), _MM_HINT_T0);
          _mm_prefetch(reinterpret_cast<const char*>(r1 + ahead + j), _MM_HINT_T0);
          _mm_prefetch(reinterpret_cast<const char*>(r2 + ahead + j), _MM_HINT_T0);
          _mm_prefetch(reinterpret_cast<const char*>(r3 + ahead + j), _MM_HINT_T0);
          _mm_prefetch(reinterpret_cast<const char*>(r4 + ahead + j), _MM_HINT_T0);
          _mm_prefetch(reinterpret_cast<const char*>(r5 + ahead + j), _MM_HINT_T0);
          _mm_prefetch(reinterpret_cast<const char*>(r6 + ahead + j), _MM_HINT_T0);
          _mm_prefetch(reinterpret_cast<const char*>(r7 + ahead + j), _MM_HINT_T0);
          accumulate(j);
          accumulate(j + 2);
          accumulate(j + 4);
          accumulate(j + 6);
        }
        for (; j + 2 <= solved; j += 2) accumulate(j);
        const __m128d lanes[kPanel] = {c0, c1, c2, c3, c4, c5, c6, c7};
        for (std::ptrdiff_t r = 0; r < kPanel; ++r) {
          double sum = _mm_cvtsd_f64(_mm_add_sd(lanes[r], _mm_unpackhi_pd(lanes[r], lanes[r])));
          if (j < solved) sum += l[(first + r) * stride + pi + j] * solution[j];
          x[first + r] += -1.0 * sum;
        }
        i = pi;
      }
#endif
      for (; i < pi; ++i) {
        const double* row = l + i * stride + pi;
        double even = 0.0, odd = 0.0;
        std::ptrdiff_t j = 0;
        for (; j + 2 <= solved; j += 2) {
          even = row[j] * solution[j] + even;
          odd = row[j + 1] * solution[j + 1] + odd;
        }
        double sum = even + odd;
        if (j < solved) sum += row[j] * solution[j];
        x[i] += -1.0 * sum;
      }
    }
    // Within the panel, from its last row up (Eigen's own expression, so its own summation).
    for (std::ptrdiff_t k = 0; k < width; ++k) {
      const std::ptrdiff_t i = pi - k - 1;
      const std::ptrdiff_t s = i + 1;
      if (k > 0) {
        x[i] -= (transposed.row(i).segment(s, k).transpose().cwiseProduct(Eigen::Map<const Eigen::VectorXd>(x + s, k)))
                    .sum();
      }
      if (x[i] != 0.0) x[i] /= transposed(i, i);
    }
  }
}

void SubtractTwoProducts(const double* a, std::ptrdiff_t stride, std::ptrdiff_t rows, std::ptrdiff_t cols,
                         const double* x, const double* y, double* u, double* v, FactorKernelIsa isa) {
#if defined(IDLEARN_FACTOR_KERNELS_AVX2)
  if (UseAvx2(isa)) {
    SubtractTwoProductsAvx2(a, stride, rows, cols, x, y, u, v);
    return;
  }
#else
  (void)isa;
#endif
  SubtractTwoProductsBaseline(a, stride, rows, cols, x, y, u, v);
}

}  // namespace idlearn
