// The ESN stage's inputs as the esn, predict and imagine commands read them: the arm and
// hand maps of som.h5 (codebooks, z-score statistics, feature names) and the dataset's
// subsampled trial steps of those features.
#pragma once

#include <filesystem>

#include "bench/pipeline/distributed_features.h"
#include "bench/pipeline/esn_stage.h"
#include "core/distributed/communicator.h"
#include "core/esn/primitive_prediction.h"
#include "datasets/dataset_io.h"

namespace nicobench::cli {

// @param widths  if not null, receives the two maps' grid widths.
// @throws InputError naming som.h5 or the dataset on unusable data.
pipeline::EsnInputs LoadEsnInputs(const Dataset& dataset, const std::filesystem::path& som_path,
                                  int stride, esn::MapWidths* widths = nullptr);

// The same on every rank of `world`, each reading only its rows of the dataset at `path`
// (bench/pipeline/distributed_esn.h); a single rank reads the whole file.
pipeline::EsnInputs LoadEsnInputs(const std::filesystem::path& dataset,
                                  const std::filesystem::path& som_path, int stride,
                                  const Parallelism& parallelism, const Communicator& world,
                                  pipeline::CommunicationVolume* volume,
                                  esn::MapWidths* widths = nullptr);

}  // namespace nicobench::cli
