#pragma once
/// @file
/// The run-time choice of instruction set for the GP's vectorised kernels (the factor update's loops and
/// products, the kernel exponential): AVX-512 or AVX2 where the CPU has them, else the default build's SSE2.
/// Every kernel's paths do the same IEEE operations in the same order, so the choice changes speed, never bits.

namespace idlearn {

/// Which instruction set a kernel uses. kAuto picks the widest this CPU supports (checked once) among the
/// kernel's versions: AVX-512 (the factor update's rotation sweeps and products), else AVX2, else SSE2. The
/// explicit choices exist for tests; each falls back to the next narrower one where the CPU or the kernel
/// lacks it (kAvx512 to kAvx2, kAvx2 to kBaseline).
enum class KernelIsa { kAuto, kBaseline, kAvx2, kAvx512 };

/// True if kAuto runs the AVX2 versions on this CPU (and this build has them).
bool KernelsUseAvx2();

/// True if kAuto runs the AVX-512 versions (of the kernels that have one) on this CPU (and this build has them).
bool KernelsUseAvx512();

/// True if a kernel asked for `isa` runs its AVX2 version here (or, having one, its AVX-512 version, if
/// UseAvx512): any choice but kBaseline, and KernelsUseAvx2().
bool UseAvx2(KernelIsa isa);

/// True if a kernel with an AVX-512 version asked for `isa` runs it here: kAuto or kAvx512, and
/// KernelsUseAvx512().
bool UseAvx512(KernelIsa isa);

/// The widest instruction set kAuto uses on this CPU: "avx512", "avx2" or "sse2".
const char* KernelIsaName();

}  // namespace idlearn
