#include "solvers/counter_based_normal.h"

#include <cmath>

namespace idlearn {

std::uint64_t MixBits(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

double CounterBasedNormal(std::uint64_t seed, std::uint64_t counter, std::uint64_t stream) {
  const std::uint64_t key = MixBits(MixBits(seed ^ MixBits(counter)) ^ (stream * 0xD1B54A32D192ED03ULL));
  const std::uint64_t a = MixBits(key);
  const std::uint64_t b = MixBits(key ^ 0xA0761D6478BD642FULL);
  // Uniforms in (0, 1] and [0, 1) from the top 53 bits.
  const double u1 = (static_cast<double>(a >> 11) + 1.0) * 0x1.0p-53;
  const double u2 = static_cast<double>(b >> 11) * 0x1.0p-53;
  constexpr double kTwoPi = 6.283185307179586476925286766559;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(kTwoPi * u2);
}

}  // namespace idlearn
