#include "core/som/som_config.h"

#include <algorithm>
#include <cmath>

#include "core/common/check.h"

namespace nicobench::som {

double Schedule::At(double t) const {
  if (kind == Kind::kLinear) return start + (end - start) * t;
  return start * std::pow(end / start, t);
}

std::string ScheduleKindName(Schedule::Kind kind) {
  return kind == Schedule::Kind::kLinear ? "linear" : "exponential";
}

Schedule::Kind ParseScheduleKind(const std::string& name, const std::string& field) {
  if (name == "linear") return Schedule::Kind::kLinear;
  NB_THROW_UNLESS(name == "exponential",
                  field << ": expected \"linear\" or \"exponential\", got \"" << name << "\"");
  return Schedule::Kind::kExponential;
}

std::string InitialisationName(Initialisation init) {
  return init == Initialisation::kPca ? "pca" : "random_samples";
}

Initialisation ParseInitialisation(const std::string& name, const std::string& field) {
  if (name == "pca") return Initialisation::kPca;
  NB_THROW_UNLESS(name == "random_samples",
                  field << ": expected \"pca\" or \"random_samples\", got \"" << name << "\"");
  return Initialisation::kRandomSamples;
}

std::string AlgorithmName(Algorithm algorithm) {
  return algorithm == Algorithm::kOnline ? "online" : "batch";
}

Algorithm ParseAlgorithm(const std::string& name, const std::string& field) {
  if (name == "online") return Algorithm::kOnline;
  NB_THROW_UNLESS(name == "batch",
                  field << ": expected \"online\" or \"batch\", got \"" << name << "\"");
  return Algorithm::kBatch;
}

namespace {
void ValidateSchedule(const Schedule& s, const char* field, bool at_most_one) {
  NB_THROW_UNLESS(std::isfinite(s.start) && std::isfinite(s.end) && s.start > 0 && s.end > 0,
                  "som config: " << field << ": expected start > 0 and end > 0, got " << s.start
                                 << " -> " << s.end);
  if (at_most_one) {
    NB_THROW_UNLESS(s.start <= 1 && s.end <= 1, "som config: " << field
                                                               << ": expected values <= 1, got "
                                                               << s.start << " -> " << s.end);
  }
}
}  // namespace

void SomConfig::Validate() const {
  NB_THROW_UNLESS(rows >= 1 && cols >= 1, "som config: grid: expected rows >= 1 and cols >= 1, got "
                                              << rows << "x" << cols);
  NB_THROW_UNLESS(epochs >= 1, "som config: epochs: expected >= 1, got " << epochs);
  ValidateSchedule(alpha, "alpha", true);
  ValidateSchedule(sigma, "sigma", false);
  NB_THROW_UNLESS(neighbourhood_cutoff > 0,
                  "som config: neighbourhood_cutoff: expected > 0, got " << neighbourhood_cutoff);
}

SomConfig DefaultSomConfig(int rows, int cols, Algorithm algorithm) {
  SomConfig config;
  config.rows = rows;
  config.cols = cols;
  config.algorithm = algorithm;
  config.sigma = {std::max(1.0, std::max(rows, cols) / 2.0), 1.0, Schedule::Kind::kExponential};
  return config;
}

SomConfig ArmSomConfig(Algorithm algorithm) { return DefaultSomConfig(35, 35, algorithm); }
SomConfig HandSomConfig(Algorithm algorithm) { return DefaultSomConfig(18, 18, algorithm); }

}  // namespace nicobench::som
