// Deterministic random numbers keyed by (run seed, stream index).
//
// Every random draw in nicobench comes from an Rng made for one unit of work (a trial,
// a SOM initialisation, a reservoir), keyed by the run seed and that unit's index. Draws
// therefore depend only on the key, never on thread count or scheduling order.
//
// The engine is std::mt19937_64 (exactly specified by the standard). The distributions
// are our own few lines because std::uniform_real_distribution and
// std::normal_distribution are implementation-defined, and datasets must be
// byte-identical wherever they are generated.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

namespace nicobench {

// Well-known stream indices for whole-run draws, so separate stages never share a stream.
// Per-trial streams use the trial index directly (0 .. trials-1) under kTrialStreamBase.
enum class Stream : std::uint64_t {
  kTrialStreamBase = 0,
  kDatasetSplit = 1ull << 40,
  kWindowStratification,
  kSomInit,
  kSomOrder,
  kReservoir,
};

class Rng {
 public:
  // @pre none; any (seed, stream) pair is valid.
  Rng(std::uint64_t seed, std::uint64_t stream);
  Rng(std::uint64_t seed, Stream stream) : Rng(seed, static_cast<std::uint64_t>(stream)) {}

  // The key this generator was made from, for result files.
  std::uint64_t seed() const { return seed_; }
  std::uint64_t stream() const { return stream_; }

  std::uint64_t NextU64() { return engine_(); }
  // Uniform in [0, 1), 53 random bits.
  double Uniform();
  // Uniform in [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  // Uniform integer in [0, n), unbiased (rejection). @pre n > 0.
  std::uint64_t UniformInt(std::uint64_t n);
  // Standard normal (Marsaglia's polar method).
  double Normal();
  double Normal(double mean, double stddev) { return mean + stddev * Normal(); }
  // In-place Fisher-Yates shuffle.
  template <typename T>
  void Shuffle(std::vector<T>& values) {
    for (std::size_t i = values.size(); i > 1; --i) {
      std::size_t j = static_cast<std::size_t>(UniformInt(i));
      std::swap(values[i - 1], values[j]);
    }
  }

  // A seed for a sub-generator (for example ODE's global dRandSetSeed), derived from the key.
  std::uint64_t DeriveSeed(std::uint64_t salt) const;

 private:
  std::uint64_t seed_;
  std::uint64_t stream_;
  std::mt19937_64 engine_;
  bool has_spare_normal_ = false;
  double spare_normal_ = 0.0;
};

// SplitMix64 finaliser: a bijective 64-bit mix, used to turn keys into engine seeds.
std::uint64_t MixBits(std::uint64_t x);

}  // namespace nicobench
