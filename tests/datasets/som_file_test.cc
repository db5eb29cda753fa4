#include "datasets/som_file.h"

#include <gtest/gtest.h>

#include "core/common/check.h"
#include "core/common/random.h"
#include "core/som/bmu_search.h"
#include "core/som/som_trainer.h"
#include "datasets/hdf5_file.h"
#include "tests/datasets/test_directory.h"

namespace nicobench::datasets {
namespace {

MatrixXf Data(int dim, int n, std::uint64_t seed) {
  Rng rng(seed, 3);
  MatrixXf x(dim, n);
  for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = static_cast<float>(rng.Normal());
  return x;
}

StoredSom Trained(const std::string& name, int rows, int cols, int dim, som::Topology topology) {
  som::SomConfig config = som::DefaultSomConfig(rows, cols);
  config.topology = topology;
  config.epochs = 3;
  config.seed = 77;
  const MatrixXf x = Data(dim, 300, rows);
  som::TrainedSom trained = som::TrainSom(x, config, Parallelism(1));
  StoredSom s{name, config, trained.map, {}, {}, {}, x, {}, {}, {}, {}, {}, trained.history};
  for (int f = 0; f < dim; ++f) s.feature_names.push_back("feature_" + std::to_string(f));
  s.zscore_mean = VectorXd::LinSpaced(dim, -1, 1);
  s.zscore_std = VectorXd::LinSpaced(dim, 0.5, 2);
  for (int i = 0; i < 300; ++i) {
    s.window_trial.push_back(i / 10);
    s.window_start.push_back(15 * (i % 10));
    s.window_phase.push_back(i % 27);
    s.window_action.push_back(i % 7);
    s.window_grasp.push_back(i % 6);
  }
  return s;
}

class SomFileTest : public testing::TempDirTest {};

TEST_F(SomFileTest, RoundTripKeepsEverythingAndTheBmus) {
  const std::vector<StoredSom> maps = {Trained("arm", 6, 7, 13, som::Topology::kRectangular),
                                       Trained("hand", 4, 4, 9, som::Topology::kHexagonal)};
  WriteSomFile(Path("som.h5"), maps);
  const std::vector<StoredSom> back = ReadSomFile(Path("som.h5"));
  ASSERT_EQ(back.size(), 2u);
  for (std::size_t m = 0; m < 2; ++m) {
    const StoredSom& a = maps[m];
    const StoredSom& b = back[m];
    EXPECT_EQ(b.name, a.name);
    EXPECT_EQ(b.map.codebook(), a.map.codebook());
    EXPECT_EQ(b.map.grid().rows(), a.map.grid().rows());
    EXPECT_EQ(b.map.grid().topology(), a.map.grid().topology());
    EXPECT_EQ(b.feature_names, a.feature_names);
    EXPECT_EQ(b.zscore_mean, a.zscore_mean);
    EXPECT_EQ(b.zscore_std, a.zscore_std);
    EXPECT_EQ(b.windows, a.windows);
    EXPECT_EQ(b.window_trial, a.window_trial);
    EXPECT_EQ(b.window_start, a.window_start);
    EXPECT_EQ(b.window_phase, a.window_phase);
    EXPECT_EQ(b.window_action, a.window_action);
    EXPECT_EQ(b.window_grasp, a.window_grasp);
    EXPECT_EQ(b.config.epochs, a.config.epochs);
    EXPECT_EQ(b.config.seed, a.config.seed);
    EXPECT_EQ(b.config.sigma.start, a.config.sigma.start);
    EXPECT_EQ(b.config.alpha.kind, a.config.alpha.kind);
    EXPECT_EQ(b.config.algorithm, a.config.algorithm);
    ASSERT_EQ(b.history.size(), a.history.size());
    EXPECT_EQ(b.history.back().quantization_error, a.history.back().quantization_error);
    // Mapping new data with the loaded map gives the same BMUs.
    const MatrixXf fresh = Data(a.map.dimension(), 500, 99 + m);
    const som::BmuResult before = som::FindBmus(a.map, fresh, Parallelism(1));
    const som::BmuResult after = som::FindBmus(b.map, fresh, Parallelism(2));
    EXPECT_EQ(before.bmu, after.bmu);
    EXPECT_EQ(before.second, after.second);
  }
  EXPECT_EQ(ReadSomFileMap(Path("som.h5"), "hand").map.dimension(), 9);
  EXPECT_THROW(ReadSomFileMap(Path("som.h5"), "leg"), InputError);
}

TEST_F(SomFileTest, CodebookIsRowMajorOverTheGrid) {
  const StoredSom s = Trained("arm", 3, 5, 4, som::Topology::kRectangular);
  WriteSomFile(Path("som.h5"), {s});
  const h5::File file = h5::File::OpenReadOnly(Path("som.h5"));
  const RowMatrixXf codebook = h5::Read2D<float>(file, "/arm/codebook");
  ASSERT_EQ(codebook.rows(), 15);
  ASSERT_EQ(codebook.cols(), 4);
  // Row k is neuron k = row * cols + col.
  EXPECT_EQ(VectorXf(codebook.row(s.map.grid().Index(2, 3)).transpose()),
            VectorXf(s.map.codebook().col(13)));
  EXPECT_EQ(h5::ReadIntAttribute(file, "/arm", "cols"), 5);
  EXPECT_EQ(h5::ReadStringListAttribute(file, "/", "maps"), std::vector<std::string>{"arm"});
}

TEST_F(SomFileTest, InconsistentMapsAreRejectedBeforeWriting) {
  StoredSom s = Trained("arm", 3, 3, 4, som::Topology::kRectangular);
  s.feature_names.pop_back();
  EXPECT_THROW(WriteSomFile(Path("som.h5"), {s}), InputError);
  s = Trained("arm", 3, 3, 4, som::Topology::kRectangular);
  s.window_phase.pop_back();
  EXPECT_THROW(WriteSomFile(Path("som.h5"), {s}), InputError);
  EXPECT_THROW(WriteSomFile(Path("som.h5"), {s, s}), InputError);
  EXPECT_FALSE(std::filesystem::exists(Path("som.h5")));
}

TEST_F(SomFileTest, BadFilesGetErrorsNamingTheFile) {
  EXPECT_THROW(ReadSomFile(Path("missing.h5")), InputError);
  WriteSomFile(Path("som.h5"), {Trained("arm", 3, 3, 4, som::Topology::kRectangular)});
  {
    h5::File file = h5::File::OpenReadWrite(Path("som.h5"));
    h5::WriteIntAttribute(file, "/arm", "rows", 4);  // codebook no longer 4x3 neurons
    file.Close();
  }
  try {
    ReadSomFile(Path("som.h5"));
    FAIL() << "expected InputError";
  } catch (const InputError& error) {
    const std::string what = error.what();
    EXPECT_NE(what.find("som.h5"), std::string::npos) << what;
    EXPECT_NE(what.find("/arm/codebook"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace nicobench::datasets
