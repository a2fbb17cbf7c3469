#include "solvers/factor_update_kernels.h"

#include <Eigen/Core>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#include <xmmintrin.h>
#endif
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define IDLEARN_FACTOR_KERNELS_AVX2 1
#endif

namespace idlearn {
namespace {

// The kernels are written once over GCC/Clang vector types of 2 (SSE2), 4 (AVX2) and 8 (AVX-512) doubles;
// the AVX2 and AVX-512 entry points (targets "avx2" and "avx512f") inline the same templates at 4 and 8
// lanes. Each lane does the scalar loop's operations in its order, so every width gives the scalar loop's
// bits. "avx512f" implies FMA, so in a build without FMA this file is compiled without contraction
// (-ffp-contract=off, see CMakeLists.txt): a * b + c stays a multiply and an add on every path. A build with
// FMA everywhere (-march=native) contracts every path alike.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"  // 32-byte vectors in default-target helpers: always inlined
typedef double Lanes2 __attribute__((vector_size(16)));
typedef double Lanes4 __attribute__((vector_size(32)));
typedef double Lanes8 __attribute__((vector_size(64)));

template <typename V>
constexpr std::ptrdiff_t kLanes = static_cast<std::ptrdiff_t>(sizeof(V) / sizeof(double));
constexpr std::ptrdiff_t kPanel = 8;        // EIGEN_TUNE_TRIANGULAR_PANEL_WIDTH
constexpr std::ptrdiff_t kLineDoubles = 8;  // one 64-byte cache line

template <typename V>
__attribute__((always_inline)) inline V Load(const double* p) {
  V v;
  std::memcpy(&v, p, sizeof(V));
  return v;
}
template <typename V>
__attribute__((always_inline)) inline void Store(double* p, V v) {
  std::memcpy(p, &v, sizeof(V));
}
template <typename V>
__attribute__((always_inline)) inline V Splat(double x) {
  V v;
  for (std::ptrdiff_t k = 0; k < kLanes<V>; ++k) v[k] = x;
  return v;
}

/// The rotation sweep's step (see RotateBelowDiagonal) for the lanes of V at offset i.
template <typename V, bool kForward>
__attribute__((always_inline)) inline void RotateStep(double* column, double* w, double* d, double* forward,
                                                      std::ptrdiff_t i, const V (&r)[7]) {
  // r: cos, sin, 1 / cos of the update; the same of the downdate; the forward pivot.
  const V wi = Load<V>(w + i), di = Load<V>(d + i);
  const V after_update = (Load<V>(column + i) + r[1] * wi) * r[2];
  Store<V>(w + i, r[0] * wi - r[1] * after_update);
  const V after_downdate = (after_update - r[4] * di) * r[5];
  Store<V>(d + i, r[3] * di - r[4] * after_downdate);
  Store<V>(column + i, after_downdate);
  if (kForward) Store<V>(forward + i, Load<V>(forward + i) - r[6] * after_downdate);
}

template <typename V, bool kForward>
__attribute__((always_inline)) inline void Rotate(double* column, double* w, double* d, double* forward,
                                                  double forward_pivot, std::ptrdiff_t count,
                                                  const PlaneRotation& update, const PlaneRotation& downdate,
                                                  const double* next) {
  const V r[7] = {Splat<V>(update.cos),   Splat<V>(update.sin),   Splat<V>(update.inverse_cos),
                  Splat<V>(downdate.cos), Splat<V>(downdate.sin), Splat<V>(downdate.inverse_cos),
                  Splat<V>(forward_pivot)};
  const double* ahead = next != nullptr ? next : column;  // without a next column, a harmless prefetch
  std::ptrdiff_t i = 0;
  for (; i + kLineDoubles <= count; i += kLineDoubles) {
    __builtin_prefetch(ahead + i, 0, 3);
#pragma GCC unroll 4
    for (std::ptrdiff_t k = 0; k < kLineDoubles; k += kLanes<V>)
      RotateStep<V, kForward>(column, w, d, forward, i + k, r);
  }
  for (; i + kLanes<V> <= count; i += kLanes<V>) RotateStep<V, kForward>(column, w, d, forward, i, r);
  for (; i < count; ++i) {
    const double after_update = (column[i] + update.sin * w[i]) * update.inverse_cos;
    w[i] = update.cos * w[i] - update.sin * after_update;
    const double after_downdate = (after_update - downdate.sin * d[i]) * downdate.inverse_cos;
    d[i] = downdate.cos * d[i] - downdate.sin * after_downdate;
    column[i] = after_downdate;
    if (kForward) forward[i] -= forward_pivot * after_downdate;
  }
}

/// A column's rotation splatted: cos, sin, 1 / cos of the update; the same of the downdate; the pivot.
template <typename V>
__attribute__((always_inline)) inline void SplatColumnRotation(const ColumnRotation& c, V (&r)[7]) {
  r[0] = Splat<V>(c.update.cos);
  r[1] = Splat<V>(c.update.sin);
  r[2] = Splat<V>(c.update.inverse_cos);
  r[3] = Splat<V>(c.downdate.cos);
  r[4] = Splat<V>(c.downdate.sin);
  r[5] = Splat<V>(c.downdate.inverse_cos);
  r[6] = Splat<V>(c.forward_pivot);
}

/// One column's step on entries already in registers (RotateStep's operations, in its order); `entry`
/// becomes the column's new entry.
template <typename V, bool kForward>
__attribute__((always_inline)) inline void StepInRegisters(V& entry, V& w, V& d, V& forward, const V (&r)[7]) {
  const V after_update = (entry + r[1] * w) * r[2];
  w = r[0] * w - r[1] * after_update;
  entry = (after_update - r[4] * d) * r[5];
  d = r[3] * d - r[4] * entry;
  if (kForward) forward = forward - r[6] * entry;
}

/// Two consecutive columns' steps for the lanes of V at offset i: w, d and forward loaded and stored once.
template <typename V, bool kForward>
__attribute__((always_inline)) inline void RotatePairStep(double* first, double* second, double* w, double* d,
                                                          double* forward, std::ptrdiff_t i, const V (&a)[7],
                                                          const V (&b)[7]) {
  V wi = Load<V>(w + i), di = Load<V>(d + i), fi{};
  if (kForward) fi = Load<V>(forward + i);
  V first_entry = Load<V>(first + i), second_entry = Load<V>(second + i);
  StepInRegisters<V, kForward>(first_entry, wi, di, fi, a);
  StepInRegisters<V, kForward>(second_entry, wi, di, fi, b);
  Store<V>(first + i, first_entry);
  Store<V>(second + i, second_entry);
  Store<V>(w + i, wi);
  Store<V>(d + i, di);
  if (kForward) Store<V>(forward + i, fi);
}

template <typename V, bool kForward>
__attribute__((always_inline)) inline void RotatePair(double* first, double* second, double* w, double* d,
                                                      double* forward, std::ptrdiff_t count,
                                                      const ColumnRotation& first_rotation,
                                                      const ColumnRotation& second_rotation, const double* next_first,
                                                      const double* next_second) {
  V a[7], b[7];
  SplatColumnRotation<V>(first_rotation, a);
  SplatColumnRotation<V>(second_rotation, b);
  const double* ahead_first = next_first != nullptr ? next_first : first;  // else a harmless prefetch
  const double* ahead_second = next_second != nullptr ? next_second : second;
  std::ptrdiff_t i = 0;
  for (; i + kLineDoubles <= count; i += kLineDoubles) {
    __builtin_prefetch(ahead_first + i, 0, 3);
    __builtin_prefetch(ahead_second + i, 0, 3);
#pragma GCC unroll 4
    for (std::ptrdiff_t k = 0; k < kLineDoubles; k += kLanes<V>)
      RotatePairStep<V, kForward>(first, second, w, d, forward, i + k, a, b);
  }
  for (; i + kLanes<V> <= count; i += kLanes<V>) RotatePairStep<V, kForward>(first, second, w, d, forward, i, a, b);
  if (i < count) {  // the scalar loop of Rotate, one column after the other
    const double* none = nullptr;
    Rotate<V, kForward>(first + i, w + i, d + i, forward + (kForward ? i : 0), first_rotation.forward_pivot, count - i,
                        first_rotation.update, first_rotation.downdate, none);
    Rotate<V, kForward>(second + i, w + i, d + i, forward + (kForward ? i : 0), second_rotation.forward_pivot,
                        count - i, second_rotation.update, second_rotation.downdate, none);
  }
}

/// Eigen 3.4's column blocking of a column-major matrix-vector product (GeneralMatrixVector.h).
std::ptrdiff_t BlockColumns(std::ptrdiff_t stride, std::ptrdiff_t cols) {
  return cols < 128 ? cols : (stride * static_cast<std::ptrdiff_t>(sizeof(double)) < 32000 ? 16 : 4);
}

/// For each of the `products` right-hand sides x_p (x[p]) and results res[p]: res_p[i] -= sum_j a(i, j) x_p[j]
/// over columns j0 <= j < j1 (summed from j0 up, then subtracted), for rows i < rows; prefetches the same rows
/// `ahead` doubles on (the next block's columns) when `prefetch`.
template <typename V, int kProducts>
__attribute__((always_inline)) inline void SubtractProducts(const double* a, std::ptrdiff_t stride, std::ptrdiff_t rows,
                                                            std::ptrdiff_t j0, std::ptrdiff_t j1,
                                                            const double* const (&x)[kProducts],
                                                            double* const (&res)[kProducts], std::ptrdiff_t ahead,
                                                            bool prefetch) {
  constexpr std::ptrdiff_t kVectors = kLineDoubles / kLanes<V>;  // a chunk of 8 rows
  std::ptrdiff_t i = 0;
  for (; i + kLineDoubles <= rows; i += kLineDoubles) {
    V c[kProducts][kVectors];
#pragma GCC unroll 8
    for (int p = 0; p < kProducts; ++p) {
#pragma GCC unroll 4
      for (std::ptrdiff_t v = 0; v < kVectors; ++v) c[p][v] = Splat<V>(0.0);
    }
    for (std::ptrdiff_t j = j0; j < j1; ++j) {
      const double* aj = a + i + j * stride;
      if (prefetch) __builtin_prefetch(aj + ahead, 0, 3);
#pragma GCC unroll 4
      for (std::ptrdiff_t v = 0; v < kVectors; ++v) {
        const V aij = Load<V>(aj + v * kLanes<V>);
#pragma GCC unroll 8
        for (int p = 0; p < kProducts; ++p) c[p][v] = aij * Splat<V>(x[p][j]) + c[p][v];
      }
    }
#pragma GCC unroll 8
    for (int p = 0; p < kProducts; ++p) {
#pragma GCC unroll 4
      for (std::ptrdiff_t v = 0; v < kVectors; ++v) {
        double* out = res[p] + i + v * kLanes<V>;
        Store<V>(out, Load<V>(out) - c[p][v]);
      }
    }
  }
  for (; i < rows; ++i) {
    for (int p = 0; p < kProducts; ++p) {
      double c = 0.0;
      for (std::ptrdiff_t j = j0; j < j1; ++j) c += a[i + j * stride] * x[p][j];
      res[p][i] -= c;
    }
  }
}

template <typename V>
__attribute__((always_inline)) inline void SubtractTwoProductsLanes(const double* a, std::ptrdiff_t stride,
                                                                    std::ptrdiff_t rows, std::ptrdiff_t cols,
                                                                    const double* x, const double* y, double* u,
                                                                    double* v) {
  const std::ptrdiff_t block = BlockColumns(stride, cols);
  const double* const rhs[2] = {x, y};
  double* const res[2] = {u, v};
  for (std::ptrdiff_t j0 = 0; j0 < cols; j0 += block) {
    const std::ptrdiff_t j1 = j0 + block < cols ? j0 + block : cols;
    SubtractProducts<V, 2>(a, stride, rows, j0, j1, rhs, res, block * stride, j1 < cols);
  }
}

/// Below a panel of the triangular solve: res[i] -= sum_j a(i, j) x[j], j < cols (<= kPanel), prefetching the
/// same rows `ahead` doubles on (the next panel's columns).
template <typename V>
__attribute__((always_inline)) inline void SubtractPanelProduct(const double* a, std::ptrdiff_t stride,
                                                                std::ptrdiff_t rows, std::ptrdiff_t cols,
                                                                const double* x, double* res, std::ptrdiff_t ahead) {
  const double* const rhs[1] = {x};
  double* const out[1] = {res};
  SubtractProducts<V, 1>(a, stride, rows, 0, cols, rhs, out, ahead, true);
}

/// How a product's column block meets its result: res - c, res + c, or 0 + c (the first block of `res = A x`,
/// which Eigen computes as res = 0, then res + c).
enum class Accumulate { kSubtract, kAdd, kAssign };

/// res - c or res + c, one lane.
template <Accumulate kMode>
__attribute__((always_inline)) inline double Combine(double res, double c) {
  return kMode == Accumulate::kSubtract ? res - c : res + c;
}

/// Rows of one column block of a single product, res_i (op)= sum_j a(i, j) x_j (j0 <= j < j1, x_j at
/// x[j * x_stride]): kVectors vectors of rows from `first`, the last one moved up to end at `rows` if it would
/// pass it. Each row's sum starts at 0 and adds a(i, j) x_j in column order, as Eigen's product kernel does; a
/// row that two vectors share gets the same bits from both.
template <typename V, int kVectors, Accumulate kMode>
__attribute__((always_inline)) inline void ProductRows(const double* a, std::ptrdiff_t stride, std::ptrdiff_t rows,
                                                       std::ptrdiff_t first, std::ptrdiff_t j0, std::ptrdiff_t j1,
                                                       const double* x, std::ptrdiff_t x_stride, double* res) {
  constexpr std::ptrdiff_t kWidth = kLanes<V>;
  constexpr std::ptrdiff_t kLast = (kVectors - 1) * kWidth;
  const std::ptrdiff_t last = first + kLast + kWidth > rows ? rows - kWidth : first + kLast;  // the last vector
  V c[kVectors];
#pragma GCC unroll 8
  for (int v = 0; v < kVectors; ++v) c[v] = Splat<V>(0.0);
  const double* column = a + j0 * stride;
  const double* xj = x + j0 * x_stride;
  for (std::ptrdiff_t j = j0; j < j1; ++j, column += stride, xj += x_stride) {
    const V b = Splat<V>(*xj);
#pragma GCC unroll 8
    for (int v = 0; v + 1 < kVectors; ++v) c[v] = Load<V>(column + first + v * kWidth) * b + c[v];
    c[kVectors - 1] = Load<V>(column + last) * b + c[kVectors - 1];
  }
  if (last < first) {  // one vector reaching back into rows already done: only its new rows
    for (std::ptrdiff_t k = first - last; k < kWidth; ++k) {
      res[last + k] = Combine<kMode>(kMode == Accumulate::kAssign ? 0.0 : res[last + k], c[0][k]);
    }
    return;
  }
  // All results from the old values before any store: the rows the last vector shares are stored twice, equal.
  V out[kVectors];
#pragma GCC unroll 8
  for (int v = 0; v < kVectors; ++v) {
    const std::ptrdiff_t at = v + 1 < kVectors ? first + v * kWidth : last;
    const V old = kMode == Accumulate::kAssign ? Splat<V>(0.0) : Load<V>(res + at);
    out[v] = kMode == Accumulate::kSubtract ? old - c[v] : old + c[v];
  }
#pragma GCC unroll 8
  for (int v = 0; v < kVectors; ++v) Store<V>(res + (v + 1 < kVectors ? first + v * kWidth : last), out[v]);
}

/// One column block of a product for rows 0 <= i < rows (see ProductRows).
template <typename V, Accumulate kMode>
__attribute__((always_inline)) inline void ProductBlock(const double* a, std::ptrdiff_t stride, std::ptrdiff_t rows,
                                                        std::ptrdiff_t j0, std::ptrdiff_t j1, const double* x,
                                                        std::ptrdiff_t x_stride, double* res) {
  constexpr std::ptrdiff_t kWidth = kLanes<V>;
  constexpr std::ptrdiff_t kChunk = 8 * kWidth;  // 8 vectors of rows per pass over the columns, as Eigen
  std::ptrdiff_t i = 0;
  for (; i + kChunk <= rows; i += kChunk) ProductRows<V, 8, kMode>(a, stride, rows, i, j0, j1, x, x_stride, res);
  if (i == rows) return;
  if (rows < kWidth) {  // fewer rows than lanes: one at a time
    for (; i < rows; ++i) {
      double c = 0.0;
      for (std::ptrdiff_t j = j0; j < j1; ++j) c += a[i + j * stride] * x[j * x_stride];
      res[i] = Combine<kMode>(kMode == Accumulate::kAssign ? 0.0 : res[i], c);
    }
    return;
  }
  // The rest (1-8 vectors) in one pass, its last vector moved up to end at `rows`.
  switch ((rows - i + kWidth - 1) / kWidth) {
    case 1:
      ProductRows<V, 1, kMode>(a, stride, rows, i, j0, j1, x, x_stride, res);
      break;
    case 2:
      ProductRows<V, 2, kMode>(a, stride, rows, i, j0, j1, x, x_stride, res);
      break;
    case 3:
      ProductRows<V, 3, kMode>(a, stride, rows, i, j0, j1, x, x_stride, res);
      break;
    case 4:
      ProductRows<V, 4, kMode>(a, stride, rows, i, j0, j1, x, x_stride, res);
      break;
    case 5:
      ProductRows<V, 5, kMode>(a, stride, rows, i, j0, j1, x, x_stride, res);
      break;
    case 6:
      ProductRows<V, 6, kMode>(a, stride, rows, i, j0, j1, x, x_stride, res);
      break;
    case 7:
      ProductRows<V, 7, kMode>(a, stride, rows, i, j0, j1, x, x_stride, res);
      break;
    default:
      ProductRows<V, 8, kMode>(a, stride, rows, i, j0, j1, x, x_stride, res);
      break;
  }
}

/// res -= A x (kSubtract) or res = A x (kAssign) for the column-major rows x cols A, x_j at x[j * x_stride], in
/// Eigen's column blocks (after the first, kAssign adds).
template <typename V, Accumulate kMode>
__attribute__((always_inline)) inline void AccumulateProduct(const double* a, std::ptrdiff_t stride,
                                                             std::ptrdiff_t rows, std::ptrdiff_t cols, const double* x,
                                                             std::ptrdiff_t x_stride, double* res) {
  const std::ptrdiff_t block = BlockColumns(stride, cols);
  for (std::ptrdiff_t j0 = 0; j0 < cols; j0 += block) {
    const std::ptrdiff_t j1 = j0 + block < cols ? j0 + block : cols;
    if (kMode == Accumulate::kAssign && j0 > 0) {
      ProductBlock<V, Accumulate::kAdd>(a, stride, rows, j0, j1, x, x_stride, res);
    } else {
      ProductBlock<V, kMode>(a, stride, rows, j0, j1, x, x_stride, res);
    }
  }
  if (kMode == Accumulate::kAssign && cols == 0) {
    for (std::ptrdiff_t i = 0; i < rows; ++i) res[i] = 0.0;
  }
}

// The kernels as types with one entry point `Run<V>` per vector width; DispatchKernel instantiates it at the
// width the CPU and the caller's KernelIsa select.
template <bool kForward>
struct OneColumnSweep {
  template <typename V>
  __attribute__((always_inline)) static void Run(double* column, double* w, double* d, double* forward,
                                                 double forward_pivot, std::ptrdiff_t count,
                                                 const PlaneRotation& update, const PlaneRotation& downdate,
                                                 const double* next) {
    Rotate<V, kForward>(column, w, d, forward, forward_pivot, count, update, downdate, next);
  }
};
template <bool kForward>
struct TwoColumnSweep {
  template <typename V>
  __attribute__((always_inline)) static void Run(double* first, double* second, double* w, double* d, double* forward,
                                                 std::ptrdiff_t count, const ColumnRotation& a, const ColumnRotation& b,
                                                 const double* next_first, const double* next_second) {
    RotatePair<V, kForward>(first, second, w, d, forward, count, a, b, next_first, next_second);
  }
};
struct TwoProducts {
  template <typename V>
  __attribute__((always_inline)) static void Run(const double* a, std::ptrdiff_t stride, std::ptrdiff_t rows,
                                                 std::ptrdiff_t cols, const double* x, const double* y, double* u,
                                                 double* v) {
    SubtractTwoProductsLanes<V>(a, stride, rows, cols, x, y, u, v);
  }
};
template <Accumulate kMode>
struct Product {
  template <typename V>
  __attribute__((always_inline)) static void Run(const double* a, std::ptrdiff_t stride, std::ptrdiff_t rows,
                                                 std::ptrdiff_t cols, const double* x, std::ptrdiff_t x_stride,
                                                 double* res) {
    AccumulateProduct<V, kMode>(a, stride, rows, cols, x, x_stride, res);
  }
};
struct PanelProduct {
  template <typename V>
  __attribute__((always_inline)) static void Run(const double* a, std::ptrdiff_t stride, std::ptrdiff_t rows,
                                                 std::ptrdiff_t cols, const double* x, double* res,
                                                 std::ptrdiff_t ahead) {
    SubtractPanelProduct<V>(a, stride, rows, cols, x, res, ahead);
  }
};

template <typename Kernel, typename... Args>
void RunBaseline(const Args&... args) {
  Kernel::template Run<Lanes2>(args...);
}
#if defined(IDLEARN_FACTOR_KERNELS_AVX2)
template <typename Kernel, typename... Args>
__attribute__((target("avx2"))) void RunAvx2(const Args&... args) {
  Kernel::template Run<Lanes4>(args...);
}
template <typename Kernel, typename... Args>
__attribute__((target("avx512f"))) void RunAvx512(const Args&... args) {
  Kernel::template Run<Lanes8>(args...);
}
#endif
#pragma GCC diagnostic pop

/// Runs `Kernel` on `args` at the widest width `isa` allows on this CPU.
template <typename Kernel, typename... Args>
void DispatchKernel(KernelIsa isa, const Args&... args) {
#if defined(IDLEARN_FACTOR_KERNELS_AVX2)
  if (UseAvx512(isa)) {
    RunAvx512<Kernel>(args...);
    return;
  }
  if (UseAvx2(isa)) {
    RunAvx2<Kernel>(args...);
    return;
  }
#else
  (void)isa;
#endif
  RunBaseline<Kernel>(args...);
}

/// sum_t a[t] b[t] for 1 <= k < kPanel (= 8) in the order of Eigen 3.4's vectorised sum of a product of two
/// vectors without direct access (redux, LinearVectorizedTraversal, 2-lane packets from index 0): entries 0, 1
/// in one packet; from k = 4 entries 2, 3 in a second packet, added to the first, then from k = 6 entries 4, 5
/// added too; then the two lanes; then the last entry if k is odd. Below two entries a plain product. The same
/// bits as `(Map(a, k).cwiseProduct(Map(b, k))).sum()`, without its call.
double PanelDot(const double* a, const double* b, std::ptrdiff_t k) {
  if (k < 2) return a[0] * b[0];
  double lane0 = a[0] * b[0], lane1 = a[1] * b[1];
  if (k >= 4) {
    lane0 = lane0 + a[2] * b[2];
    lane1 = lane1 + a[3] * b[3];
    if (k >= 6) {
      lane0 = lane0 + a[4] * b[4];
      lane1 = lane1 + a[5] * b[5];
    }
  }
  double sum = lane0 + lane1;
  if (k % 2 == 1) sum = sum + a[k - 1] * b[k - 1];
  return sum;
}

}  // namespace

void RotateBelowDiagonal(double* column, double* w, double* d, double* forward, double forward_pivot,
                         std::ptrdiff_t count, const PlaneRotation& update, const PlaneRotation& downdate,
                         const double* next, KernelIsa isa) {
  if (forward != nullptr) {
    DispatchKernel<OneColumnSweep<true>>(isa, column, w, d, forward, forward_pivot, count, update, downdate, next);
  } else {
    DispatchKernel<OneColumnSweep<false>>(isa, column, w, d, forward, forward_pivot, count, update, downdate, next);
  }
}

void RotateTwoColumnsBelowDiagonal(double* first, double* second, double* w, double* d, double* forward,
                                   std::ptrdiff_t count, const ColumnRotation& first_rotation,
                                   const ColumnRotation& second_rotation, const double* next_first,
                                   const double* next_second, KernelIsa isa) {
  if (forward != nullptr) {
    DispatchKernel<TwoColumnSweep<true>>(isa, first, second, w, d, forward, count, first_rotation, second_rotation,
                                         next_first, next_second);
  } else {
    DispatchKernel<TwoColumnSweep<false>>(isa, first, second, w, d, forward, count, first_rotation, second_rotation,
                                          next_first, next_second);
  }
}

void SolveLower(const double* l, std::ptrdiff_t stride, std::ptrdiff_t n, double* x, KernelIsa isa) {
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
      DispatchKernel<PanelProduct>(isa, a, stride, rows, width, x + pi, x + end, ahead);
    }
  }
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
      if (k > 0) x[i] -= PanelDot(l + i * stride + s, x + s, k);
      if (x[i] != 0.0) x[i] /= transposed(i, i);
    }
  }
}

void SubtractTwoProducts(const double* a, std::ptrdiff_t stride, std::ptrdiff_t rows, std::ptrdiff_t cols,
                         const double* x, const double* y, double* u, double* v, KernelIsa isa) {
  DispatchKernel<TwoProducts>(isa, a, stride, rows, cols, x, y, u, v);
}

void SubtractProduct(const double* a, std::ptrdiff_t stride, std::ptrdiff_t rows, std::ptrdiff_t cols, const double* x,
                     std::ptrdiff_t x_stride, double* u, KernelIsa isa) {
  DispatchKernel<Product<Accumulate::kSubtract>>(isa, a, stride, rows, cols, x, x_stride, u);
}

void AssignProduct(const double* a, std::ptrdiff_t stride, std::ptrdiff_t rows, std::ptrdiff_t cols, const double* x,
                   double* u, KernelIsa isa) {
  DispatchKernel<Product<Accumulate::kAssign>>(isa, a, stride, rows, cols, x, std::ptrdiff_t{1}, u);
}

}  // namespace idlearn
