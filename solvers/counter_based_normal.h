#pragma once
/// @file
/// Reproducible Gaussian random numbers addressed by (seed, counter, stream): no generator state, so
/// the same tick gives the same numbers however often and in whatever order it is evaluated.

#include <cstdint>

namespace idlearn {

/// SplitMix64 finaliser: a bijective 64-bit mix.
std::uint64_t MixBits(std::uint64_t value);

/// A standard-normal sample (Box-Muller on two uniforms derived from the key) for `seed`, `counter`
/// (e.g. the tick) and `stream` (e.g. the vector component).
double CounterBasedNormal(std::uint64_t seed, std::uint64_t counter, std::uint64_t stream);

}  // namespace idlearn
