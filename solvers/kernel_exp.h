#pragma once
/// @file
/// The exponential of the squared-exponential kernel, exp(-d / (2 lambda^2)), fast and vectorised.

#include "solvers/kernel_isa.h"

namespace idlearn {

/// Exponents below this give exactly 0 from KernelExp: exp(-700) < 1e-304, so the kernel matrix and its
/// Cholesky factor never hold subnormal numbers (whose arithmetic is 10-100x slower).
constexpr double kKernelExpFlushExponent = -700.0;

/// exp(x) within 2 ulp (a degree-13 polynomial after reduction by ln 2), exactly 0 for
/// x < kKernelExpFlushExponent; x > 0 and NaN are passed to std::exp. Deterministic: the array form
/// below returns the same bits.
double KernelExp(double x);

/// out[i] = KernelExp(x[i]) for i < n (two at a time with SSE2 where available, four with AVX2 where `isa`
/// and the CPU allow, chosen as for the factor update's kernels); `out` may equal `x`.
void KernelExp(const double* x, double* out, int n, KernelIsa isa = KernelIsa::kAuto);

}  // namespace idlearn
