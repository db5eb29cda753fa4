// som.h5: trained SOMs with everything needed to map new data and to redraw the figures
// (layout documented in results/README.md, "som.h5").
//
// One group per map ("/arm", "/hand"):
//   codebook      float32 [rows*cols, d]  row k = neuron k, k = row * cols + col
//   feature_names string  [d]             the feature column names, in codebook order
//   zscore_mean   float64 [d]             training-set statistics of the features
//   zscore_std    float64 [d]
//   windows       float32 [n, d]          the normalised training windows
//   window_trial, window_start, window_phase, window_action, window_grasp  int32 [n]
//   history/{quantization_error, topographic_error, sigma, alpha}  float64 [epochs]
//   attributes: rows, cols, dimension, topology, algorithm, initialisation, epochs,
//     alpha_start, alpha_end, alpha_schedule, sigma_start, sigma_end, sigma_schedule,
//     neighbourhood_cutoff, seed
// File attributes: format = "nicobench-som", format_version = 3, maps = ["arm", ...].
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/common/eigen_types.h"
#include "core/som/som_config.h"
#include "core/som/som_map.h"
#include "core/som/som_trainer.h"

namespace nicobench::datasets {

inline constexpr int kSomFormatVersion = 3;

// One trained map and the data it was trained on.
struct StoredSom {
  std::string name;  // group name: "arm" or "hand"
  som::SomConfig config;
  som::SomMap map;
  std::vector<std::string> feature_names;  // [d]
  VectorXd zscore_mean;                    // [d]
  VectorXd zscore_std;                     // [d]
  MatrixXf windows;                        // [d x n], normalised, one window per column
  std::vector<std::int32_t> window_trial, window_start, window_phase, window_action,
      window_grasp;  // [n] each
  std::vector<som::EpochStats> history;
};

// Writes all maps to `path` atomically (temporary file + rename): a SomFileWriter with one
// Append of every map's windows. @throws InputError when sizes disagree (naming the map and
// field; the maps must have the same number of windows) or the file cannot be written.
void WriteSomFile(const std::filesystem::path& path, const std::vector<StoredSom>& maps);

// The five label arrays of some windows (the same length each).
struct SomWindowLabels {
  std::span<const std::int32_t> trial, start, phase, action, grasp;
};

// som.h5 written with the windows given in consecutive parts, so that no process needs all
// of them at once (rank 0 receiving one rank's windows at a time). The file is the one
// WriteSomFile writes for the concatenated windows, byte for byte: every dataset is created
// at its final size, in WriteSomFile's order, and the window datasets are filled row range
// by row range.
class SomFileWriter {
 public:
  // `maps`: every field but the windows and their labels, which must be empty;
  // `windows`: n, the windows every map will have (all parts together).
  // @throws InputError as WriteSomFile on inconsistent maps, or if the file cannot be
  //   created.
  SomFileWriter(const std::filesystem::path& path, std::vector<StoredSom> maps,
                std::int64_t windows);
  ~SomFileWriter();  // removes the temporary file unless committed
  SomFileWriter(SomFileWriter&&) noexcept;
  SomFileWriter& operator=(SomFileWriter&&) noexcept;

  // The next m windows: windows[i] is [d_i x m] for maps[i] (one window per column);
  // labels[i] their labels. @throws InputError when a count or shape disagrees, or the
  //   parts would exceed n.
  void Append(std::span<const MatrixXf* const> windows, std::span<const SomWindowLabels> labels);
  void Append(std::span<const MatrixXf> windows, std::span<const SomWindowLabels> labels);
  std::int64_t windows_written() const;

  // @throws InputError unless exactly n windows were appended; then closes the file and
  //   renames it into place. Until then only the temporary file exists, so a crash leaves
  //   no som.h5 that looks whole.
  void Commit();

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// Reads every map listed in the file's `maps` attribute.
// @throws InputError naming the file and object on a missing file, a wrong format or
//   version, or inconsistent shapes.
std::vector<StoredSom> ReadSomFile(const std::filesystem::path& path);

// The map called `name`. @throws InputError when the file has no such map.
StoredSom ReadSomFileMap(const std::filesystem::path& path, const std::string& name);

}  // namespace nicobench::datasets
