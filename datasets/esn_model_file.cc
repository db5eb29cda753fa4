#include "datasets/esn_model_file.h"

#include <cstdint>

#include "core/common/check.h"
#include "core/common/output_file.h"
#include "datasets/hdf5_file.h"

namespace nicobench::datasets {

void WriteEsnModel(const std::filesystem::path& path, const EsnModel& m) {
  const int n = m.reservoir.units;
  NB_THROW_UNLESS(m.w_res.rows() == n && m.w_res.cols() == n && m.w_in.rows() == n &&
                      m.w_out.rows() == n + (m.bias ? 1 : 0),
                  path.string() << ": ESN model: inconsistent weight shapes");
  OutputFile out(path);
  {
    h5::File f = h5::File::Create(out.temp_path(), path.string());
    h5::WriteMatrix(f, "/W_res", m.w_res);
    h5::WriteMatrix(f, "/W_in", m.w_in);
    h5::WriteMatrix(f, "/W_out", m.w_out);
    f.CreateGroup("/test");
    std::vector<std::int32_t> ids, frame, truth, predicted;
    std::vector<std::int64_t> offsets = {0};
    for (const esn::TrialPredictions& t : m.test) {
      ids.push_back(t.trial_id);
      frame.insert(frame.end(), t.frame.begin(), t.frame.end());
      truth.insert(truth.end(), t.truth.begin(), t.truth.end());
      predicted.insert(predicted.end(), t.predicted.begin(), t.predicted.end());
      offsets.push_back(static_cast<std::int64_t>(frame.size()));
    }
    h5::Write1D(f, "/test/trial_ids", ids);
    h5::Write1D(f, "/test/offsets", offsets);
    h5::Write1D(f, "/test/frame", frame);
    h5::Write1D(f, "/test/true_phase", truth);
    h5::Write1D(f, "/test/predicted_phase", predicted);
    h5::WriteStringAttribute(f, "/", "format", "nicobench-esn-model");
    h5::WriteIntAttribute(f, "/", "format_version", kEsnModelFormatVersion);
    h5::WriteStringAttribute(f, "/", "run", m.run);
    h5::WriteStringAttribute(f, "/", "context", std::string(esn::ContextName(m.context)));
    h5::WriteIntAttribute(f, "/", "units", n);
    h5::WriteIntAttribute(f, "/", "input_dims", static_cast<int>(m.w_in.cols()));
    h5::WriteDoubleAttribute(f, "/", "spectral_radius", m.reservoir.spectral_radius);
    h5::WriteDoubleAttribute(f, "/", "leak", m.reservoir.leak);
    h5::WriteDoubleAttribute(f, "/", "input_scaling", m.reservoir.input_scaling);
    h5::WriteDoubleAttribute(f, "/", "connectivity", m.reservoir.connectivity);
    h5::WriteDoubleAttribute(f, "/", "lambda", m.lambda);
    h5::WriteIntAttribute(f, "/", "bias", m.bias ? 1 : 0);
    h5::WriteUint64Attribute(f, "/", "seed", m.reservoir.seed);
    h5::WriteUint64Attribute(f, "/", "run_index", m.reservoir.run_index);
    h5::WriteUint64Attribute(f, "/", "reservoir_key",
                             esn::ReservoirKey(m.reservoir.seed, m.reservoir.run_index));
    h5::WriteIntAttribute(f, "/", "stride", m.stride);
    h5::WriteIntAttribute(f, "/", "warmup_steps", m.warmup_steps);
    h5::WriteDoubleAttribute(f, "/", "distance_mean", m.distance.mean);
    h5::WriteDoubleAttribute(f, "/", "distance_stddev", m.distance.stddev);
    h5::WriteStringListAttribute(f, "/", "arm_features", m.arm_features);
    h5::WriteStringListAttribute(f, "/", "hand_features", m.hand_features);
    h5::WriteStringAttribute(f, "/", "input_layout", m.input_layout);
    f.Close();
  }
  out.Commit();
}

EsnModel ReadEsnModel(const std::filesystem::path& path) {
  const h5::File f = h5::File::OpenReadOnly(path);
  h5::RequireFormat(f, "nicobench-esn-model", kEsnModelFormatVersion, "nicobench ESN model file");
  EsnModel m;
  m.run = h5::ReadStringAttribute(f, "/", "run");
  m.context =
      esn::ParseContext(h5::ReadStringAttribute(f, "/", "context"), path.string() + ": context");
  m.reservoir.units = static_cast<int>(h5::ReadIntAttribute(f, "/", "units"));
  m.reservoir.spectral_radius = h5::ReadDoubleAttribute(f, "/", "spectral_radius");
  m.reservoir.leak = h5::ReadDoubleAttribute(f, "/", "leak");
  m.reservoir.input_scaling = h5::ReadDoubleAttribute(f, "/", "input_scaling");
  m.reservoir.connectivity = h5::ReadDoubleAttribute(f, "/", "connectivity");
  m.reservoir.seed = h5::ReadUint64Attribute(f, "/", "seed");
  m.reservoir.run_index = h5::ReadUint64Attribute(f, "/", "run_index");
  m.lambda = h5::ReadDoubleAttribute(f, "/", "lambda");
  m.bias = h5::ReadIntAttribute(f, "/", "bias") != 0;
  m.stride = static_cast<int>(h5::ReadIntAttribute(f, "/", "stride"));
  m.warmup_steps = static_cast<int>(h5::ReadIntAttribute(f, "/", "warmup_steps"));
  m.distance.mean = static_cast<float>(h5::ReadDoubleAttribute(f, "/", "distance_mean"));
  m.distance.stddev = static_cast<float>(h5::ReadDoubleAttribute(f, "/", "distance_stddev"));
  m.arm_features = h5::ReadStringListAttribute(f, "/", "arm_features");
  m.hand_features = h5::ReadStringListAttribute(f, "/", "hand_features");
  m.input_layout = h5::ReadStringAttribute(f, "/", "input_layout");
  m.w_res = h5::Read2D<float>(f, "/W_res");
  m.w_in = h5::Read2D<float>(f, "/W_in");
  m.w_out = h5::Read2D<double>(f, "/W_out");
  const int n = m.reservoir.units;
  NB_THROW_UNLESS(m.w_res.rows() == n && m.w_res.cols() == n,
                  f.Where("/W_res") << ": expected [" << n << ", " << n << "]");
  NB_THROW_UNLESS(m.w_in.rows() == n, f.Where("/W_in") << ": expected " << n << " rows");
  NB_THROW_UNLESS(m.w_out.rows() == n + (m.bias ? 1 : 0),
                  f.Where("/W_out") << ": expected " << n + (m.bias ? 1 : 0) << " rows");
  const auto ids = h5::Read1D<std::int32_t>(f, "/test/trial_ids");
  const auto offsets = h5::Read1D<std::int64_t>(f, "/test/offsets");
  const auto frame = h5::Read1D<std::int32_t>(f, "/test/frame");
  const auto truth = h5::Read1D<std::int32_t>(f, "/test/true_phase");
  const auto predicted = h5::Read1D<std::int32_t>(f, "/test/predicted_phase");
  NB_THROW_UNLESS(offsets.size() == ids.size() + 1 && offsets.front() == 0 &&
                      offsets.back() == static_cast<std::int64_t>(frame.size()) &&
                      truth.size() == frame.size() && predicted.size() == frame.size(),
                  f.Where("/test") << ": offsets, frame and phase arrays do not agree");
  for (std::size_t i = 0; i < ids.size(); ++i) {
    NB_THROW_UNLESS(offsets[i] <= offsets[i + 1], f.Where("/test/offsets") << ": not ascending");
    esn::TrialPredictions t;
    t.trial_id = ids[i];
    t.frame.assign(frame.begin() + offsets[i], frame.begin() + offsets[i + 1]);
    t.truth.assign(truth.begin() + offsets[i], truth.begin() + offsets[i + 1]);
    t.predicted.assign(predicted.begin() + offsets[i], predicted.begin() + offsets[i + 1]);
    m.test.push_back(std::move(t));
  }
  return m;
}

}  // namespace nicobench::datasets
