#include "core/common/random.h"

#include <cmath>

#include "core/common/check.h"

namespace nicobench {

std::uint64_t MixBits(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

namespace {
// Two rounds of mixing so that (seed, stream) and (stream, seed) give unrelated engines.
std::uint64_t KeyToEngineSeed(std::uint64_t seed, std::uint64_t stream) {
  return MixBits(MixBits(seed) ^ (stream * 0xd1342543de82ef95ull + 0x2545f4914f6cdd1dull));
}
}  // namespace

Rng::Rng(std::uint64_t seed, std::uint64_t stream)
    : seed_(seed), stream_(stream), engine_(KeyToEngineSeed(seed, stream)) {}

double Rng::Uniform() {
  return static_cast<double>(engine_() >> 11) * 0x1.0p-53;
}

std::uint64_t Rng::UniformInt(std::uint64_t n) {
  NB_DEMAND(n > 0);
  // Reject the top partial block so every residue is equally likely.
  const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n;
  std::uint64_t x;
  do {
    x = engine_();
  } while (x >= limit);
  return x % n;
}

double Rng::Normal() {
  if (has_spare_normal_) {
    has_spare_normal_ = false;
    return spare_normal_;
  }
  double u, v, s;
  do {
    u = 2.0 * Uniform() - 1.0;
    v = 2.0 * Uniform() - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double factor = std::sqrt(-2.0 * std::log(s) / s);
  spare_normal_ = v * factor;
  has_spare_normal_ = true;
  return u * factor;
}

std::uint64_t Rng::DeriveSeed(std::uint64_t salt) const {
  return MixBits(KeyToEngineSeed(seed_, stream_) ^ MixBits(salt));
}

}  // namespace nicobench
