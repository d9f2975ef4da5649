#pragma once
/// The project's random source: every draw comes from a seed the user gave, and the sequence
/// is the same on every platform and standard library (mt19937_64 is fully specified; the
/// conversion to uniform and normal variates is our own, not the library's
/// implementation-defined distributions).
#include <cstdint>
#include <random>

namespace mbobs {

class RandomGenerator {
public:
  explicit RandomGenerator(std::uint64_t seed) : engine_(seed) {}
  /// Uniform in (0, 1), 53 random bits.
  double uniform() {
    return (static_cast<double>(engine_() >> 11) + 0.5) * 0x1.0p-53;
  }
  /// Standard normal variate (Marsaglia's polar method, both values of a pair used).
  double normal();

private:
  std::mt19937_64 engine_;
  bool hasSpare_ = false;
  double spare_ = 0.0;
};

}  // namespace mbobs
