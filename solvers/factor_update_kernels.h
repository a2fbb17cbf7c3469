#pragma once
/// @file
/// The inner loops of SquaredExponentialGp's O(n^2) Cholesky factor update and the matrix-vector products of
/// its O(n^3) factorisation and gradient, vectorised with SSE2 (the default build) and, where the CPU has them,
/// with AVX2 and (the rotation sweeps, SubtractTwoProducts and SolveLower) AVX-512 chosen at run time. Every
/// path does the same IEEE operations per entry in the same order (no fused multiply-add, no reordered sums),
/// so they return the same bits as each other and as the scalar loops and Eigen expressions they replace.

#include <cstddef>

#include "solvers/kernel_isa.h"

namespace idlearn {

/// The cosine, sine and 1 / cosine of one rotation of the factor update.
struct PlaneRotation {
  double cos;
  double sin;
  double inverse_cos;
};

/// One column of the factor update's sweep, for each of the `count` entries i below the diagonal:
/// u = (l_i + s_u w_i) / c_u, w_i = c_u w_i - s_u u (the Givens update by w), then
/// l_i = (u - s_d d_i) / c_d, d_i = c_d d_i - s_d l_i (the hyperbolic downdate by d); with `forward` not
/// null, also forward_i -= forward_pivot * l_i (the column's step of the forward substitution z = L^-1 y).
/// `next` (may be null) is prefetched alongside (count entries): the next column's entries, so that the
/// sweep's stream from memory overlaps its arithmetic.
void RotateBelowDiagonal(double* column, double* w, double* d, double* forward, double forward_pivot,
                         std::ptrdiff_t count, const PlaneRotation& update, const PlaneRotation& downdate,
                         const double* next, KernelIsa isa = KernelIsa::kAuto);

/// One column's rotations of the sweep and its forward pivot (see RotateBelowDiagonal).
struct ColumnRotation {
  PlaneRotation update;
  PlaneRotation downdate;
  double forward_pivot;
};

/// Two consecutive columns of the sweep in one pass: for each of the `count` entries i (the rows below both
/// diagonals), first column `first`'s step with `first_rotation`, then column `second`'s with
/// `second_rotation`, each as RotateBelowDiagonal does it (forward may be null; the pivots are then unused).
/// Every entry sees the same operations in the same order as two RotateBelowDiagonal calls, so the same bits,
/// while w, d and forward are read and written once for both columns. `next_first` and `next_second` (may be
/// null) are prefetched alongside: the next two columns' entries.
void RotateTwoColumnsBelowDiagonal(double* first, double* second, double* w, double* d, double* forward,
                                   std::ptrdiff_t count, const ColumnRotation& first_rotation,
                                   const ColumnRotation& second_rotation, const double* next_first,
                                   const double* next_second, KernelIsa isa = KernelIsa::kAuto);

/// u -= A x and v -= A y for the column-major `rows` x `cols` matrix A (column stride `stride` >= rows), A
/// read once. Each entry is summed as Eigen 3.4's matrix-vector product `u.noalias() -= A * x` sums it
/// (columns in blocks of `cols` if cols < 128, else 16 if stride * 8 < 32000, else 4; each block's products
/// summed in column order from 0, then subtracted), so both results are bitwise those of two Eigen products
/// when rows > 1 (Eigen computes a single row as a dot product; callers keep Eigen for that case).
void SubtractTwoProducts(const double* a, std::ptrdiff_t stride, std::ptrdiff_t rows, std::ptrdiff_t cols,
                         const double* x, const double* y, double* u, double* v, KernelIsa isa = KernelIsa::kAuto);

/// u -= A x for the column-major `rows` x `cols` matrix A (column stride `stride` >= rows), x_j read at
/// x[j * x_stride] (a row of a column-major matrix, say). Each entry is summed as Eigen 3.4's
/// `u.noalias() -= A * x` sums it (see SubtractTwoProducts; a strided x is read where it lies, which Eigen's
/// column-major product does too), so the same bits when rows > 1 (callers keep Eigen's dot product for one row).
void SubtractProduct(const double* a, std::ptrdiff_t stride, std::ptrdiff_t rows, std::ptrdiff_t cols, const double* x,
                     std::ptrdiff_t x_stride, double* u, KernelIsa isa = KernelIsa::kAuto);

/// u = A x for the column-major `rows` x `cols` matrix A (column stride `stride` >= rows) with Eigen 3.4's
/// `u.noalias() = A * x` operations: u set to 0, then each column block's sum (blocks as in
/// SubtractTwoProducts) added, so the same bits when rows > 1. u must not overlap A or x.
void AssignProduct(const double* a, std::ptrdiff_t stride, std::ptrdiff_t rows, std::ptrdiff_t cols, const double* x,
                   double* u, KernelIsa isa = KernelIsa::kAuto);

/// Solves L x = b in place (b given in x) for the lower triangle of the column-major n x n factor L (column
/// stride `stride`), with the operations and order of Eigen 3.4's `L.triangularView<Eigen::Lower>().solveInPlace(x)`
/// (panels of 8 columns: within a panel column by column, below it each row's products summed from the
/// panel's first column, then subtracted), so the same bits; each panel prefetches the next one's columns.
void SolveLower(const double* l, std::ptrdiff_t stride, std::ptrdiff_t n, double* x, KernelIsa isa = KernelIsa::kAuto);

/// Solves L^T x = b in place (b given in x) for the lower triangle of the column-major n x n factor L (column
/// stride `stride`), with the operations and order of Eigen 3.4's
/// `L.triangularView<Eigen::Lower>().transpose().solveInPlace(x)` (panels of 8 rows from the last; each
/// row's product with the solved entries in two lanes, then their sum), so the same bits; each panel
/// prefetches the next one's columns so that reading L from memory overlaps the arithmetic.
void SolveTransposedLower(const double* l, std::ptrdiff_t stride, std::ptrdiff_t n, double* x);

}  // namespace idlearn
