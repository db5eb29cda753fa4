#include "core/esn/reservoir_config.h"

#include <cmath>

#include "core/common/check.h"

namespace nicobench::esn {

void ValidateReservoirConfig(const ReservoirConfig& c) {
  NB_THROW_UNLESS(c.units >= 1 && c.units <= 20000,
                  "reservoir.units: expected 1..20000, got " << c.units);
  NB_THROW_UNLESS(c.spectral_radius > 0.0 && std::isfinite(c.spectral_radius),
                  "reservoir.spectral_radius: expected > 0, got " << c.spectral_radius);
  NB_THROW_UNLESS(c.leak > 0.0 && c.leak <= 1.0,
                  "reservoir.leak: expected in (0, 1], got " << c.leak);
  NB_THROW_UNLESS(c.input_scaling > 0.0 && std::isfinite(c.input_scaling),
                  "reservoir.input_scaling: expected > 0, got " << c.input_scaling);
  NB_THROW_UNLESS(c.connectivity > 0.0 && c.connectivity <= 1.0,
                  "reservoir.connectivity: expected in (0, 1], got " << c.connectivity);
}

}  // namespace nicobench::esn
