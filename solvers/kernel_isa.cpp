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

bool UseAvx2(KernelIsa isa) { return isa != KernelIsa::kBaseline && KernelsUseAvx2(); }

}  // namespace idlearn
