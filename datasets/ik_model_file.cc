#include "datasets/ik_model_file.h"

#include <cstdint>
#include <string>
#include <vector>

#include "core/common/check.h"
#include "core/common/input_file.h"
#include "core/common/output_file.h"
#include "datasets/hdf5_file.h"

namespace nicobench::datasets {
namespace {

constexpr const char* kFormat = "nicobench-ik-network";

std::string LayerPath(std::size_t i, const char* what) {
  return "/layers/" + std::to_string(i) + "/" + what;
}

void WritePercentiles(h5::File& f, const std::string& stem, const sim::ErrorPercentiles& e) {
  h5::WriteDoubleAttribute(f, "/report", stem + "_p50", e.p50);
  h5::WriteDoubleAttribute(f, "/report", stem + "_p90", e.p90);
  h5::WriteDoubleAttribute(f, "/report", stem + "_p99", e.p99);
  h5::WriteDoubleAttribute(f, "/report", stem + "_max", e.max);
}

sim::ErrorPercentiles ReadPercentiles(const h5::File& f, const std::string& stem) {
  return {h5::ReadDoubleAttribute(f, "/report", stem + "_p50"),
          h5::ReadDoubleAttribute(f, "/report", stem + "_p90"),
          h5::ReadDoubleAttribute(f, "/report", stem + "_p99"),
          h5::ReadDoubleAttribute(f, "/report", stem + "_max")};
}

template <int N>
void WriteVector(h5::File& f, const char* path, const Eigen::Matrix<double, N, 1>& v) {
  h5::Write1D<double>(f, path, std::vector<double>(v.data(), v.data() + N));
}

template <int N>
Eigen::Matrix<double, N, 1> ReadVector(const h5::File& f, const char* path) {
  const std::vector<double> values = h5::Read1D<double>(f, path);
  NB_THROW_UNLESS(static_cast<int>(values.size()) == N,
                  f.Where(path) << ": expected " << N << " values, got " << values.size());
  return Eigen::Map<const Eigen::Matrix<double, N, 1>>(values.data());
}

}  // namespace

void WriteIkModel(const std::filesystem::path& path, const sim::TrainedIkNetwork& m) {
  std::string why;
  NB_THROW_UNLESS(sim::IsValidIkNetwork(m.network, &why), path.string() << ": IK network: " << why);
  OutputFile out(path);
  {
    h5::File f = h5::File::Create(out.temp_path(), path.string());
    for (std::size_t i = 0; i < m.network.layers.size(); ++i) {
      f.CreateGroup("/layers/" + std::to_string(i));
      h5::WriteMatrix(f, LayerPath(i, "weights"), m.network.layers[i].weights);
      const Eigen::VectorXf& b = m.network.layers[i].bias;
      h5::Write1D<float>(f, LayerPath(i, "bias"), std::vector<float>(b.data(), b.data() + b.size()));
    }
    WriteVector(f, "/input_mean", m.network.input_mean);
    WriteVector(f, "/input_scale", m.network.input_scale);
    WriteVector(f, "/output_mean", m.network.output_mean);
    WriteVector(f, "/output_scale", m.network.output_scale);
    f.CreateGroup("/training");
    const sim::IkTrainingOptions& o = m.options;
    h5::Write1D<std::int32_t>(f, "/training/hidden",
                              std::vector<std::int32_t>(o.hidden.begin(), o.hidden.end()));
    h5::WriteStringAttribute(f, "/", "format", kFormat);
    h5::WriteIntAttribute(f, "/", "format_version", kIkModelFormatVersion);
    h5::WriteIntAttribute(f, "/", "layers", static_cast<std::int64_t>(m.network.layers.size()));
    h5::WriteStringAttribute(f, "/", "kinematics_hash", m.kinematics_hash);
    h5::WriteStringAttribute(f, "/", "source_tree", m.source_tree);
    h5::WriteStringAttribute(f, "/", "training_options", sim::DescribeIkTrainingOptions(o));
    h5::WriteUint64Attribute(f, "/", "seed", o.seed);
    h5::WriteIntAttribute(f, "/", "training_samples", o.training_samples);
    h5::WriteIntAttribute(f, "/", "held_out_samples", o.held_out_samples);
    h5::WriteIntAttribute(f, "/", "epochs", o.epochs);
    h5::WriteIntAttribute(f, "/", "batch_size", o.batch_size);
    h5::WriteDoubleAttribute(f, "/", "learning_rate", o.learning_rate);
    h5::WriteDoubleAttribute(f, "/", "final_learning_rate", o.final_learning_rate);
    h5::WriteDoubleAttribute(f, "/", "beta1", o.beta1);
    h5::WriteDoubleAttribute(f, "/", "beta2", o.beta2);
    h5::WriteDoubleAttribute(f, "/", "epsilon", o.epsilon);
    f.CreateGroup("/report");
    const sim::IkTrainingReport& r = m.report;
    h5::WriteIntAttribute(f, "/report", "held_out_poses", r.held_out_poses);
    WritePercentiles(f, "network_position_m", r.network_position_m);
    WritePercentiles(f, "network_orientation_rad", r.network_orientation_rad);
    WritePercentiles(f, "refined_position_m", r.refined_position_m);
    WritePercentiles(f, "refined_orientation_rad", r.refined_orientation_rad);
    WritePercentiles(f, "dls_position_m", r.dls_position_m);
    WritePercentiles(f, "dls_orientation_rad", r.dls_orientation_rad);
    h5::WriteDoubleAttribute(f, "/report", "refined_converged_fraction", r.refined_converged_fraction);
    h5::WriteDoubleAttribute(f, "/report", "dls_converged_fraction", r.dls_converged_fraction);
    h5::WriteDoubleAttribute(f, "/report", "final_training_loss", r.final_training_loss);
    h5::WriteDoubleAttribute(f, "/report", "training_seconds", r.training_seconds);
    h5::WriteIntAttribute(f, "/report", "threads", r.threads);
    f.Close();
  }
  out.Commit();
}

std::int64_t ReadIkModelFormatVersion(const std::filesystem::path& path) {
  // A file from before format 3 is not opened (its metadata carry no checksums): a stale
  // cache, to be retrained, not an error.
  RequireRegularFile(path, "an HDF5 file");
  const int superblock = h5::SuperblockVersion(path);
  if (superblock >= 0 && superblock < h5::kChecksummedSuperblockVersion) return 0;
  const h5::File f = h5::File::OpenReadOnly(path);
  if (!h5::HasAttribute(f, "/", "format_version")) return -1;
  return h5::ReadIntAttribute(f, "/", "format_version");
}

sim::TrainedIkNetwork ReadIkModel(const std::filesystem::path& path) {
  const h5::File f = h5::File::OpenReadOnly(path);
  h5::RequireFormat(f, kFormat, kIkModelFormatVersion, "nicobench IK network file");
  sim::TrainedIkNetwork m;
  const std::int64_t layers = h5::ReadIntAttribute(f, "/", "layers");
  NB_THROW_UNLESS(layers >= 1 && layers <= 64,
                  path.string() << ": layers: expected 1..64, got " << layers);
  for (std::int64_t i = 0; i < layers; ++i) {
    sim::IkNetworkLayer layer;
    layer.weights = h5::Read2D<float>(f, LayerPath(i, "weights"));
    const std::vector<float> b = h5::Read1D<float>(f, LayerPath(i, "bias"));
    layer.bias = Eigen::Map<const Eigen::VectorXf>(b.data(), static_cast<Eigen::Index>(b.size()));
    m.network.layers.push_back(std::move(layer));
  }
  m.network.input_mean = ReadVector<sim::kIkNetworkInputs>(f, "/input_mean");
  m.network.input_scale = ReadVector<sim::kIkNetworkInputs>(f, "/input_scale");
  m.network.output_mean = ReadVector<sim::kNumArmJoints>(f, "/output_mean");
  m.network.output_scale = ReadVector<sim::kNumArmJoints>(f, "/output_scale");
  std::string why;
  NB_THROW_UNLESS(sim::IsValidIkNetwork(m.network, &why), path.string() << ": IK network: " << why);

  sim::IkTrainingOptions& o = m.options;
  const std::vector<std::int32_t> hidden = h5::Read1D<std::int32_t>(f, "/training/hidden");
  o.hidden.assign(hidden.begin(), hidden.end());
  m.kinematics_hash = h5::ReadStringAttribute(f, "/", "kinematics_hash");
  // Absent in the files of earlier builds: unknown code.
  if (h5::HasAttribute(f, "/", "source_tree")) {
    m.source_tree = h5::ReadStringAttribute(f, "/", "source_tree");
  }
  o.seed = h5::ReadUint64Attribute(f, "/", "seed");
  o.training_samples = static_cast<int>(h5::ReadIntAttribute(f, "/", "training_samples"));
  o.held_out_samples = static_cast<int>(h5::ReadIntAttribute(f, "/", "held_out_samples"));
  o.epochs = static_cast<int>(h5::ReadIntAttribute(f, "/", "epochs"));
  o.batch_size = static_cast<int>(h5::ReadIntAttribute(f, "/", "batch_size"));
  o.learning_rate = h5::ReadDoubleAttribute(f, "/", "learning_rate");
  o.final_learning_rate = h5::ReadDoubleAttribute(f, "/", "final_learning_rate");
  o.beta1 = h5::ReadDoubleAttribute(f, "/", "beta1");
  o.beta2 = h5::ReadDoubleAttribute(f, "/", "beta2");
  o.epsilon = h5::ReadDoubleAttribute(f, "/", "epsilon");
  NB_THROW_UNLESS(h5::ReadStringAttribute(f, "/", "training_options") ==
                      sim::DescribeIkTrainingOptions(o),
                  path.string() << ": training_options: does not match the stored options");

  sim::IkTrainingReport& r = m.report;
  r.held_out_poses = static_cast<int>(h5::ReadIntAttribute(f, "/report", "held_out_poses"));
  r.network_position_m = ReadPercentiles(f, "network_position_m");
  r.network_orientation_rad = ReadPercentiles(f, "network_orientation_rad");
  r.refined_position_m = ReadPercentiles(f, "refined_position_m");
  r.refined_orientation_rad = ReadPercentiles(f, "refined_orientation_rad");
  r.dls_position_m = ReadPercentiles(f, "dls_position_m");
  r.dls_orientation_rad = ReadPercentiles(f, "dls_orientation_rad");
  r.refined_converged_fraction = h5::ReadDoubleAttribute(f, "/report", "refined_converged_fraction");
  r.dls_converged_fraction = h5::ReadDoubleAttribute(f, "/report", "dls_converged_fraction");
  r.final_training_loss = h5::ReadDoubleAttribute(f, "/report", "final_training_loss");
  r.training_seconds = h5::ReadDoubleAttribute(f, "/report", "training_seconds");
  r.threads = static_cast<int>(h5::ReadIntAttribute(f, "/report", "threads"));
  return m;
}

}  // namespace nicobench::datasets
