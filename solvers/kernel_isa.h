#pragma once
/// @file
/// The run-time choice of instruction set for the GP's vectorised kernels (the factor update's loops and
/// products, the kernel exponential): AVX2 where the CPU has it, else the default build's SSE2. Every kernel's
/// paths do the same IEEE operations in the same order, so the choice changes speed, never bits.

namespace idlearn {

/// Which instruction set a kernel uses: kAuto picks AVX2 if the CPU supports it (checked once), else SSE2.
/// The explicit choices exist for tests; kAvx2 falls back to kBaseline where AVX2 is unavailable.
enum class KernelIsa { kAuto, kBaseline, kAvx2 };

/// True if kAuto runs the AVX2 versions on this CPU (and this build has them).
bool KernelsUseAvx2();

/// True if a kernel asked for `isa` runs its AVX2 version here: kAuto or kAvx2, and KernelsUseAvx2().
bool UseAvx2(KernelIsa isa);

}  // namespace idlearn
