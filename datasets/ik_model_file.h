// IK network model files: the learned IK network's weights and normalisation, the
// training configuration and seed it was trained with, the hash of the URDF kinematics it
// was trained on, and its held-out training report.
//
// Layout (HDF5; row-major arrays as h5py shows them):
//   /layers/<i>/weights float32 [outputs, inputs], /layers/<i>/bias float32 [outputs],
//     i = 0 .. layers-1 (hidden tanh layers, then the linear output layer)
//   /input_mean, /input_scale   float64 [9]  x_n = (x - mean) / scale
//   /output_mean, /output_scale float64 [6]  q = mean + scale * y
//   /training/hidden            int32 [hidden layers]
//   root attributes: format = "nicobench-ik-network", format_version = 3, layers,
//     kinematics_hash, source_tree (the code that trained it, GeneratorSourceTree; absent
//     in earlier files), training_options (the "key=value" text matched by the cache),
//     seed, training_samples, held_out_samples, epochs, batch_size, learning_rate,
//     final_learning_rate, beta1, beta2, epsilon
//   /report attributes: held_out_poses, {network,refined,dls}_{position_m,orientation_rad}
//     _{p50,p90,p99,max}, refined_converged_fraction, dls_converged_fraction,
//     final_training_loss, training_seconds, threads
#pragma once

#include <filesystem>

#include "sim/control/ik_network_training.h"

namespace nicobench::datasets {

inline constexpr int kIkModelFormatVersion = 3;

// Writes atomically (temporary file + rename). @throws InputError on an invalid network
// or an unwritable path.
void WriteIkModel(const std::filesystem::path& path, const sim::TrainedIkNetwork& model);

// @throws InputError naming the file (and object) on a missing or non-HDF5 file, a wrong
// format or version, missing objects, or inconsistent shapes / non-finite weights.
sim::TrainedIkNetwork ReadIkModel(const std::filesystem::path& path);

// The root attribute format_version of an IK network file, -1 when it has none, or 0 for a
// file written before format 3 (HDF5 metadata without checksums, so not read further).
// @throws InputError on a missing or non-HDF5 file.
std::int64_t ReadIkModelFormatVersion(const std::filesystem::path& path);

}  // namespace nicobench::datasets
