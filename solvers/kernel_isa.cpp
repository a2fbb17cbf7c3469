#include "solvers/kernel_isa.h"

namespace idlearn {

bool KernelsUseAvx2() {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  static const bool supported = __builtin_cpu_supports("avx2");
  return supported;
#else
  return false;
#endif
}

bool KernelsUseAvx512() {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  static const bool supported = KernelsUseAvx2() && __builtin_cpu_supports("avx512f");
  return supported;
#else
  return false;
#endif
}

bool UseAvx2(KernelIsa isa) { return isa != KernelIsa::kBaseline && KernelsUseAvx2(); }

bool UseAvx512(KernelIsa isa) { return (isa == KernelIsa::kAuto || isa == KernelIsa::kAvx512) && KernelsUseAvx512(); }

const char* KernelIsaName() { return KernelsUseAvx512() ? "avx512" : KernelsUseAvx2() ? "avx2" : "sse2"; }

}  // namespace idlearn
