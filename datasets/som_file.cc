#include "datasets/som_file.h"

#include <algorithm>
#include <array>
#include <span>

#include "core/common/check.h"
#include "core/common/output_file.h"
#include "datasets/hdf5_file.h"

namespace nicobench::datasets {

namespace {

// The label datasets of a map's windows, in file order, and the labels of a part in that
// order.
constexpr std::array<const char*, 5> kWindowLabels = {
    "window_trial", "window_start", "window_phase", "window_action", "window_grasp"};
std::array<std::span<const std::int32_t>, 5> InFileOrder(const SomWindowLabels& labels) {
  return {labels.trial, labels.start, labels.phase, labels.action, labels.grasp};
}

void CheckStored(const StoredSom& s) {
  const auto d = static_cast<std::size_t>(s.map.dimension());
  const std::string where = "som map \"" + s.name + "\": ";
  NB_THROW_UNLESS(!s.name.empty() && s.name.find('/') == std::string::npos,
                  "som map: name: expected a non-empty name without '/', got \"" << s.name << "\"");
  NB_THROW_UNLESS(s.feature_names.size() == d, where << "feature_names: expected " << d
                                                     << " names, got " << s.feature_names.size());
  NB_THROW_UNLESS(static_cast<std::size_t>(s.zscore_mean.size()) == d &&
                      static_cast<std::size_t>(s.zscore_std.size()) == d,
                  where << "zscore_mean/zscore_std: expected " << d << " values, got "
                        << s.zscore_mean.size() << "/" << s.zscore_std.size());
  NB_THROW_UNLESS(s.windows.cols() == 0 || static_cast<std::size_t>(s.windows.rows()) == d,
                  where << "windows: expected dimension " << d << ", got " << s.windows.rows());
  const auto n = static_cast<std::size_t>(s.windows.cols());
  for (const auto* labels :
       {&s.window_trial, &s.window_start, &s.window_phase, &s.window_action, &s.window_grasp}) {
    NB_THROW_UNLESS(labels->size() == n,
                    where << "window labels: expected " << n << " entries, got " << labels->size());
  }
  NB_THROW_UNLESS(s.config.rows == s.map.grid().rows() && s.config.cols == s.map.grid().cols(),
                  where << "config: expected grid " << s.map.grid().rows() << "x"
                        << s.map.grid().cols() << ", got " << s.config.rows << "x"
                        << s.config.cols);
}

// Every object of map `s` in WriteSomFile's order, with `windows` windows: the window
// datasets are created at that size, for SomFileWriter::Append to fill.
void WriteMapWithoutWindows(h5::File& file, const StoredSom& s, std::int64_t windows) {
  const std::string g = "/" + s.name;
  file.CreateGroup(g);
  // [d x K] column-major is [K, d] row-major: neuron k is row k of the dataset.
  h5::WriteMatrix(file, g + "/codebook", s.map.codebook().transpose());
  h5::WriteStrings(file, g + "/feature_names", s.feature_names);
  h5::Write1D<double>(file, g + "/zscore_mean",
                      std::span<const double>(s.zscore_mean.data(), s.zscore_mean.size()));
  h5::Write1D<double>(file, g + "/zscore_std",
                      std::span<const double>(s.zscore_std.data(), s.zscore_std.size()));
  const auto n = static_cast<hsize_t>(windows);
  h5::CreateArray(file, g + "/windows", h5::Element::kFloat32,
                  {n, static_cast<hsize_t>(s.map.dimension())});
  for (const char* labels : kWindowLabels) {
    h5::CreateArray(file, g + "/" + labels, h5::Element::kInt32, {n});
  }
  std::vector<double> qe, te, sigma, alpha;
  for (const som::EpochStats& e : s.history) {
    qe.push_back(e.quantization_error);
    te.push_back(e.topographic_error);
    sigma.push_back(e.sigma);
    alpha.push_back(e.alpha);
  }
  file.CreateGroup(g + "/history");
  h5::Write1D(file, g + "/history/quantization_error", qe);
  h5::Write1D(file, g + "/history/topographic_error", te);
  h5::Write1D(file, g + "/history/sigma", sigma);
  h5::Write1D(file, g + "/history/alpha", alpha);

  const som::SomConfig& c = s.config;
  h5::WriteIntAttribute(file, g, "rows", s.map.grid().rows());
  h5::WriteIntAttribute(file, g, "cols", s.map.grid().cols());
  h5::WriteIntAttribute(file, g, "dimension", s.map.dimension());
  h5::WriteStringAttribute(file, g, "topology", som::TopologyName(s.map.grid().topology()));
  h5::WriteStringAttribute(file, g, "algorithm", som::AlgorithmName(c.algorithm));
  h5::WriteStringAttribute(file, g, "initialisation", som::InitialisationName(c.initialisation));
  h5::WriteIntAttribute(file, g, "epochs", c.epochs);
  h5::WriteDoubleAttribute(file, g, "alpha_start", c.alpha.start);
  h5::WriteDoubleAttribute(file, g, "alpha_end", c.alpha.end);
  h5::WriteStringAttribute(file, g, "alpha_schedule", som::ScheduleKindName(c.alpha.kind));
  h5::WriteDoubleAttribute(file, g, "sigma_start", c.sigma.start);
  h5::WriteDoubleAttribute(file, g, "sigma_end", c.sigma.end);
  h5::WriteStringAttribute(file, g, "sigma_schedule", som::ScheduleKindName(c.sigma.kind));
  h5::WriteDoubleAttribute(file, g, "neighbourhood_cutoff", c.neighbourhood_cutoff);
  h5::WriteUint64Attribute(file, g, "seed", c.seed);
}

StoredSom ReadOne(const h5::File& file, const std::string& name) {
  const std::string g = "/" + name;
  NB_THROW_UNLESS(file.Exists(g), file.Where(g) << ": missing map group");
  const int rows = static_cast<int>(h5::ReadIntAttribute(file, g, "rows"));
  const int cols = static_cast<int>(h5::ReadIntAttribute(file, g, "cols"));
  NB_THROW_UNLESS(rows >= 1 && cols >= 1,
                  file.Where(g) << ": rows/cols: expected >= 1, got " << rows << "x" << cols);
  const std::string where = file.Where(g);
  som::SomConfig c;
  c.rows = rows;
  c.cols = cols;
  c.topology =
      som::ParseTopology(h5::ReadStringAttribute(file, g, "topology"), where + "@topology");
  c.algorithm =
      som::ParseAlgorithm(h5::ReadStringAttribute(file, g, "algorithm"), where + "@algorithm");
  c.initialisation = som::ParseInitialisation(h5::ReadStringAttribute(file, g, "initialisation"),
                                              where + "@initialisation");
  c.epochs = static_cast<int>(h5::ReadIntAttribute(file, g, "epochs"));
  c.alpha = {h5::ReadDoubleAttribute(file, g, "alpha_start"),
             h5::ReadDoubleAttribute(file, g, "alpha_end"),
             som::ParseScheduleKind(h5::ReadStringAttribute(file, g, "alpha_schedule"),
                                    where + "@alpha_schedule")};
  c.sigma = {h5::ReadDoubleAttribute(file, g, "sigma_start"),
             h5::ReadDoubleAttribute(file, g, "sigma_end"),
             som::ParseScheduleKind(h5::ReadStringAttribute(file, g, "sigma_schedule"),
                                    where + "@sigma_schedule")};
  c.neighbourhood_cutoff = h5::ReadDoubleAttribute(file, g, "neighbourhood_cutoff");
  c.seed = h5::ReadUint64Attribute(file, g, "seed");

  const RowMatrixXf codebook = h5::Read2D<float>(file, g + "/codebook");
  NB_THROW_UNLESS(codebook.rows() == static_cast<Eigen::Index>(rows) * cols && codebook.cols() >= 1,
                  file.Where(g + "/codebook") << ": expected [" << rows * cols << ", d >= 1], got ["
                                              << codebook.rows() << ", " << codebook.cols() << "]");
  const Eigen::Index d = codebook.cols();
  StoredSom s{name, c, som::SomMap(c.grid(), codebook.transpose()), {}, {}, {}, {}, {}, {}, {}, {},
              {},   {}};
  s.feature_names = h5::ReadStrings(file, g + "/feature_names");
  const std::vector<double> mean = h5::Read1D<double>(file, g + "/zscore_mean");
  const std::vector<double> stddev = h5::Read1D<double>(file, g + "/zscore_std");
  s.zscore_mean = Eigen::Map<const VectorXd>(mean.data(), static_cast<Eigen::Index>(mean.size()));
  s.zscore_std =
      Eigen::Map<const VectorXd>(stddev.data(), static_cast<Eigen::Index>(stddev.size()));
  const RowMatrixXf windows = h5::Read2D<float>(file, g + "/windows");
  NB_THROW_UNLESS(windows.cols() == d || windows.rows() == 0,
                  file.Where(g + "/windows") << ": expected [n, " << d << "], got ["
                                             << windows.rows() << ", " << windows.cols() << "]");
  s.windows = windows.transpose();
  if (windows.rows() == 0) s.windows.resize(d, 0);
  s.window_trial = h5::Read1D<std::int32_t>(file, g + "/window_trial");
  s.window_start = h5::Read1D<std::int32_t>(file, g + "/window_start");
  s.window_phase = h5::Read1D<std::int32_t>(file, g + "/window_phase");
  s.window_action = h5::Read1D<std::int32_t>(file, g + "/window_action");
  s.window_grasp = h5::Read1D<std::int32_t>(file, g + "/window_grasp");
  // Older maps spell the key "quantisation_error"; both spellings are read.
  const std::string qe_path = file.Exists(g + "/history/quantization_error")
                                  ? g + "/history/quantization_error"
                                  : g + "/history/quantisation_error";
  const std::vector<double> qe = h5::Read1D<double>(file, qe_path);
  const std::vector<double> te = h5::Read1D<double>(file, g + "/history/topographic_error");
  const std::vector<double> sigma = h5::Read1D<double>(file, g + "/history/sigma");
  const std::vector<double> alpha = h5::Read1D<double>(file, g + "/history/alpha");
  NB_THROW_UNLESS(te.size() == qe.size() && sigma.size() == qe.size() && alpha.size() == qe.size(),
                  file.Where(g + "/history")
                      << ": expected arrays of equal length, got " << qe.size() << ", " << te.size()
                      << ", " << sigma.size() << ", " << alpha.size());
  for (std::size_t e = 0; e < qe.size(); ++e) {
    s.history.push_back({static_cast<int>(e), sigma[e], alpha[e], qe[e], te[e]});
  }
  try {
    CheckStored(s);
  } catch (const InputError& error) {
    throw InputError(file.name() + ": " + error.what());
  }
  return s;
}

}  // namespace

struct SomFileWriter::State {
  explicit State(const std::filesystem::path& path)
      : out(path), file(h5::File::Create(out.temp_path(), path.string())) {}
  OutputFile out;  // declared before `file`: the file is closed before its temporary goes
  h5::File file;
  std::vector<std::string> names;
  std::vector<Eigen::Index> dimensions;
  std::int64_t windows = 0;
  std::int64_t written = 0;
  bool committed = false;
};

SomFileWriter::SomFileWriter(const std::filesystem::path& path, std::vector<StoredSom> maps,
                             std::int64_t windows) {
  NB_THROW_UNLESS(windows >= 0, path.string() << ": windows: expected >= 0, got " << windows);
  std::vector<std::string> names;
  for (const StoredSom& s : maps) {
    CheckStored(s);  // so also no labels
    NB_THROW_UNLESS(s.windows.cols() == 0,
                    "som map \"" << s.name << "\": windows: expected none before the parts, got "
                                 << s.windows.cols());
    NB_THROW_UNLESS(std::find(names.begin(), names.end(), s.name) == names.end(),
                    "som map \"" << s.name << "\": expected unique map names, got it twice");
    names.push_back(s.name);
  }
  state_ = std::make_unique<State>(path);
  State& state = *state_;
  h5::File& file = state.file;
  h5::WriteStringAttribute(file, "/", "format", "nicobench-som");
  h5::WriteIntAttribute(file, "/", "format_version", kSomFormatVersion);
  h5::WriteStringListAttribute(file, "/", "maps", names);
  for (const StoredSom& s : maps) {
    WriteMapWithoutWindows(file, s, windows);
    state.dimensions.push_back(s.map.dimension());
  }
  state.names = std::move(names);
  state.windows = windows;
}

SomFileWriter::~SomFileWriter() = default;
SomFileWriter::SomFileWriter(SomFileWriter&&) noexcept = default;
SomFileWriter& SomFileWriter::operator=(SomFileWriter&&) noexcept = default;

void SomFileWriter::Append(std::span<const MatrixXf> windows,
                           std::span<const SomWindowLabels> labels) {
  std::vector<const MatrixXf*> each;
  for (const MatrixXf& w : windows) each.push_back(&w);
  Append(std::span<const MatrixXf* const>(each), labels);
}

void SomFileWriter::Append(std::span<const MatrixXf* const> windows,
                           std::span<const SomWindowLabels> labels) {
  NB_DEMAND(state_ != nullptr && !state_->committed);
  State& state = *state_;
  h5::File& file = state.file;
  const std::size_t maps = state.names.size();
  NB_THROW_UNLESS(windows.size() == maps && labels.size() == maps,
                  file.name() << ": expected the windows and labels of " << maps << " maps, got "
                              << windows.size() << " and " << labels.size());
  const Eigen::Index m = maps == 0 ? 0 : windows[0]->cols();
  for (std::size_t i = 0; i < maps; ++i) {
    const std::string where = file.name() + ": som map \"" + state.names[i] + "\": ";
    NB_THROW_UNLESS(windows[i]->cols() == m, where << "windows: expected " << m
                                                   << " windows as in the first map's part, got "
                                                   << windows[i]->cols());
    NB_THROW_UNLESS(m == 0 || windows[i]->rows() == state.dimensions[i],
                    where << "windows: expected dimension " << state.dimensions[i] << ", got "
                          << windows[i]->rows());
    for (const std::span<const std::int32_t> values : InFileOrder(labels[i])) {
      NB_THROW_UNLESS(
          static_cast<Eigen::Index>(values.size()) == m,
          where << "window labels: expected " << m << " entries, got " << values.size());
    }
  }
  NB_THROW_UNLESS(m <= state.windows - state.written,
                  file.name() << ": expected " << state.windows << " windows in all, got "
                              << state.written + m << " with this part");
  const auto begin = static_cast<hsize_t>(state.written);
  const auto count = static_cast<hsize_t>(m);
  for (std::size_t i = 0; i < maps; ++i) {
    const std::string g = "/" + state.names[i];
    // [d x m] column-major is [m, d] row-major: window j is row begin + j of the dataset.
    h5::WriteRows(file, g + "/windows", begin, count, windows[i]->data());
    const auto values = InFileOrder(labels[i]);
    for (std::size_t k = 0; k < kWindowLabels.size(); ++k) {
      h5::WriteRows(file, g + "/" + kWindowLabels[k], begin, count, values[k].data());
    }
  }
  state.written += m;
}

std::int64_t SomFileWriter::windows_written() const {
  NB_DEMAND(state_ != nullptr);
  return state_->written;
}

void SomFileWriter::Commit() {
  NB_DEMAND(state_ != nullptr && !state_->committed);
  State& state = *state_;
  NB_THROW_UNLESS(state.written == state.windows, state.file.name()
                                                      << ": expected " << state.windows
                                                      << " windows, got " << state.written);
  state.file.Close();
  state.out.Commit();
  state.committed = true;
}

void WriteSomFile(const std::filesystem::path& path, const std::vector<StoredSom>& maps) {
  std::vector<StoredSom> without_windows;
  std::vector<const MatrixXf*> windows;
  std::vector<SomWindowLabels> labels;
  for (const StoredSom& s : maps) {
    CheckStored(s);
    NB_THROW_UNLESS(s.windows.cols() == maps.front().windows.cols(),
                    "som map \"" << s.name << "\": windows: expected as many as map \""
                                 << maps.front().name << "\" (" << maps.front().windows.cols()
                                 << "), got " << s.windows.cols());
    without_windows.push_back({.name = s.name,
                               .config = s.config,
                               .map = s.map,
                               .feature_names = s.feature_names,
                               .zscore_mean = s.zscore_mean,
                               .zscore_std = s.zscore_std,
                               .windows = {},
                               .window_trial = {},
                               .window_start = {},
                               .window_phase = {},
                               .window_action = {},
                               .window_grasp = {},
                               .history = s.history});
    windows.push_back(&s.windows);
    labels.push_back(
        {s.window_trial, s.window_start, s.window_phase, s.window_action, s.window_grasp});
  }
  const std::int64_t n = maps.empty() ? 0 : maps.front().windows.cols();
  SomFileWriter writer(path, std::move(without_windows), n);
  writer.Append(std::span<const MatrixXf* const>(windows), labels);
  writer.Commit();
}

std::vector<StoredSom> ReadSomFile(const std::filesystem::path& path) {
  const h5::File file = h5::File::OpenReadOnly(path);
  h5::RequireFormat(file, "nicobench-som", kSomFormatVersion, "nicobench SOM file");
  std::vector<StoredSom> maps;
  for (const std::string& name : h5::ReadStringListAttribute(file, "/", "maps")) {
    maps.push_back(ReadOne(file, name));
  }
  return maps;
}

StoredSom ReadSomFileMap(const std::filesystem::path& path, const std::string& name) {
  std::vector<StoredSom> maps = ReadSomFile(path);
  for (StoredSom& s : maps) {
    if (s.name == name) return std::move(s);
  }
  NB_THROW_UNLESS(false, path.string() << ": expected a map \"" << name << "\", found "
                                       << maps.size() << " other map(s)");
  return std::move(maps.front());
}

}  // namespace nicobench::datasets
