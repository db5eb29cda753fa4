#include "datasets/som_file.h"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "core/common/check.h"
#include "core/common/random.h"
#include "core/som/bmu_search.h"
#include "core/som/som_trainer.h"
#include "datasets/hdf5_file.h"
#include "tests/common/input_error.h"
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

std::string FileBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

StoredSom WithoutWindows(StoredSom s) {
  s.windows = MatrixXf();
  for (auto* labels :
       {&s.window_trial, &s.window_start, &s.window_phase, &s.window_action, &s.window_grasp}) {
    labels->clear();
  }
  return s;
}

// Windows [begin, begin + count) of every map: the matrices and their labels' spans.
struct Part {
  std::vector<MatrixXf> windows;
  std::vector<SomWindowLabels> labels;
};
Part PartOf(const std::vector<StoredSom>& maps, Eigen::Index begin, Eigen::Index count) {
  Part part;
  const auto b = static_cast<std::size_t>(begin), c = static_cast<std::size_t>(count);
  for (const StoredSom& s : maps) {
    part.windows.push_back(s.windows.middleCols(begin, count));
    part.labels.push_back(
        {std::span(s.window_trial).subspan(b, c), std::span(s.window_start).subspan(b, c),
         std::span(s.window_phase).subspan(b, c), std::span(s.window_action).subspan(b, c),
         std::span(s.window_grasp).subspan(b, c)});
  }
  return part;
}

std::vector<StoredSom> TwoMaps() {
  return {Trained("arm", 6, 7, 13, som::Topology::kRectangular),
          Trained("hand", 4, 4, 9, som::Topology::kHexagonal)};
}

std::vector<StoredSom> WithoutWindows(const std::vector<StoredSom>& maps) {
  std::vector<StoredSom> out;
  for (const StoredSom& s : maps) out.push_back(WithoutWindows(s));
  return out;
}

TEST_F(SomFileTest, WindowsInPartsGiveTheBytesOfWriteSomFile) {
  const std::vector<StoredSom> maps = TwoMaps();
  WriteSomFile(Path("whole.h5"), maps);
  const std::string whole = FileBytes(Path("whole.h5"));
  ASSERT_GT(whole.size(), 300u * (13 + 9) * 4);
  const std::vector<std::vector<Eigen::Index>> part_lists = {
      {300}, {150, 150}, {100, 0, 200}, {7, 200, 93}, {0, 300, 0}, {1, 298, 1}};
  for (const auto& parts : part_lists) {
    SCOPED_TRACE(::testing::PrintToString(parts));
    SomFileWriter writer(Path("parts.h5"), WithoutWindows(maps), 300);
    Eigen::Index begin = 0;
    for (const Eigen::Index count : parts) {
      const Part part = PartOf(maps, begin, count);
      writer.Append(part.windows, part.labels);
      begin += count;
      EXPECT_EQ(writer.windows_written(), begin);
    }
    writer.Commit();
    EXPECT_TRUE(FileBytes(Path("parts.h5")) == whole);
    const std::vector<StoredSom> back = ReadSomFile(Path("parts.h5"));
    ASSERT_EQ(back.size(), 2u);
    for (std::size_t m = 0; m < 2; ++m) {
      EXPECT_EQ(back[m].windows, maps[m].windows);
      EXPECT_EQ(back[m].window_trial, maps[m].window_trial);
      EXPECT_EQ(back[m].window_start, maps[m].window_start);
      EXPECT_EQ(back[m].window_phase, maps[m].window_phase);
      EXPECT_EQ(back[m].window_action, maps[m].window_action);
      EXPECT_EQ(back[m].window_grasp, maps[m].window_grasp);
      EXPECT_EQ(back[m].map.codebook(), maps[m].map.codebook());
    }
  }
}

// A map of `n` windows with an untrained codebook: window datasets far larger than HDF5's
// 64 KiB sieve buffer, so that row ranges are written both through it and around it.
StoredSom Untrained(const std::string& name, int dim, int n) {
  som::SomConfig config = som::DefaultSomConfig(5, 6);
  const MatrixXf codebook = Data(dim, 30, 5);
  StoredSom s{name,
              config,
              som::SomMap(config.grid(), codebook),
              {},
              {},
              {},
              Data(dim, n, 6),
              {},
              {},
              {},
              {},
              {},
              {}};
  for (int f = 0; f < dim; ++f) s.feature_names.push_back("feature_" + std::to_string(f));
  s.zscore_mean = VectorXd::Zero(dim);
  s.zscore_std = VectorXd::Ones(dim);
  for (int i = 0; i < n; ++i) {
    s.window_trial.push_back(i / 13);
    s.window_start.push_back(i);
    s.window_phase.push_back(i % 27);
    s.window_action.push_back(i % 7);
    s.window_grasp.push_back(-i);
  }
  return s;
}

TEST_F(SomFileTest, LargeWindowsInPartsGiveTheBytesOfWriteSomFile) {
  const std::vector<StoredSom> maps = {Untrained("arm", 13, 20'000), Untrained("hand", 9, 20'000)};
  WriteSomFile(Path("whole.h5"), maps);
  const std::string whole = FileBytes(Path("whole.h5"));
  for (const auto& parts : std::vector<std::vector<Eigen::Index>>{
           {3, 1'000, 9'997, 0, 9'000}, {10'000, 10'000}, {512, 19'487, 1}}) {
    SCOPED_TRACE(::testing::PrintToString(parts));
    SomFileWriter writer(Path("parts.h5"), WithoutWindows(maps), 20'000);
    Eigen::Index begin = 0;
    for (const Eigen::Index count : parts) {
      const Part part = PartOf(maps, begin, count);
      writer.Append(part.windows, part.labels);
      begin += count;
    }
    writer.Commit();
    EXPECT_TRUE(FileBytes(Path("parts.h5")) == whole);
  }
  EXPECT_EQ(ReadSomFileMap(Path("parts.h5"), "hand").window_grasp, maps[1].window_grasp);
}

TEST_F(SomFileTest, NoWindowsInPartsGiveTheBytesOfWriteSomFile) {
  std::vector<StoredSom> maps = WithoutWindows(TwoMaps());
  WriteSomFile(Path("whole.h5"), maps);
  SomFileWriter writer(Path("parts.h5"), maps, 0);
  const Part empty = PartOf(maps, 0, 0);
  writer.Append(empty.windows, empty.labels);
  writer.Commit();
  EXPECT_TRUE(FileBytes(Path("parts.h5")) == FileBytes(Path("whole.h5")));
  EXPECT_EQ(ReadSomFile(Path("parts.h5")).at(1).windows.rows(), 9);
}

TEST_F(SomFileTest, WrongPartsAreInputErrors) {
  const std::vector<StoredSom> maps = TwoMaps();
  // Windows in the maps themselves.
  std::string error = testing::InputErrorOf([&] { SomFileWriter(Path("som.h5"), maps, 300); });
  EXPECT_NE(error.find("som map \"arm\": windows: expected none"), std::string::npos) << error;
  EXPECT_THROW(SomFileWriter(Path("som.h5"), WithoutWindows(maps), -1), InputError);

  SomFileWriter writer(Path("som.h5"), WithoutWindows(maps), 300);
  Part part = PartOf(maps, 0, 200);
  writer.Append(part.windows, part.labels);
  // More windows than announced.
  part = PartOf(maps, 100, 200);
  error = testing::InputErrorOf([&] { writer.Append(part.windows, part.labels); });
  EXPECT_NE(error.find("som.h5: expected 300 windows in all, got 400"), std::string::npos) << error;
  // A map of the wrong dimension, maps with different window counts, short labels, a
  // missing map.
  part = PartOf(maps, 200, 50);
  Part wrong = part;
  wrong.windows[1] = MatrixXf::Zero(8, 50);
  error = testing::InputErrorOf([&] { writer.Append(wrong.windows, wrong.labels); });
  EXPECT_NE(error.find("som map \"hand\": windows: expected dimension 9, got 8"), std::string::npos)
      << error;
  wrong = part;
  wrong.windows[1] = part.windows[1].leftCols(49);
  EXPECT_THROW(writer.Append(wrong.windows, wrong.labels), InputError);
  wrong = part;
  wrong.labels[0].grasp = wrong.labels[0].grasp.first(49);
  error = testing::InputErrorOf([&] { writer.Append(wrong.windows, wrong.labels); });
  EXPECT_NE(error.find("som map \"arm\": window labels: expected 50 entries, got 49"),
            std::string::npos)
      << error;
  EXPECT_THROW(writer.Append(std::span(part.windows).first(1), std::span(part.labels).first(1)),
               InputError);
  // The failed parts wrote nothing; too few windows cannot be committed.
  EXPECT_EQ(writer.windows_written(), 200);
  writer.Append(part.windows, part.labels);
  error = testing::InputErrorOf([&] { writer.Commit(); });
  EXPECT_NE(error.find("som.h5: expected 300 windows, got 250"), std::string::npos) << error;
  EXPECT_FALSE(std::filesystem::exists(Path("som.h5")));
}

TEST_F(SomFileTest, WriteSomFileNeedsTheSameWindowCountInEveryMap) {
  std::vector<StoredSom> maps = TwoMaps();
  maps[1] = WithoutWindows(maps[1]);
  const std::string error = testing::InputErrorOf([&] { WriteSomFile(Path("som.h5"), maps); });
  EXPECT_NE(error.find("som map \"hand\": windows: expected as many as map \"arm\" (300), got 0"),
            std::string::npos)
      << error;
  EXPECT_FALSE(std::filesystem::exists(Path("som.h5")));
}

TEST_F(SomFileTest, OnlyCommitPutsSomH5InPlace) {
  const std::vector<StoredSom> maps = TwoMaps();
  const auto files = [&] {
    std::vector<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(dir_)) {
      names.push_back(entry.path().filename().string());
    }
    return names;
  };
  {
    SomFileWriter writer(Path("som.h5"), WithoutWindows(maps), 300);
    const Part part = PartOf(maps, 0, 300);
    writer.Append(part.windows, part.labels);
    EXPECT_FALSE(std::filesystem::exists(Path("som.h5")));
    EXPECT_EQ(files().size(), 1u);  // the temporary file
  }
  // Destroyed without Commit: nothing left.
  EXPECT_TRUE(files().empty());
  SomFileWriter writer(Path("som.h5"), WithoutWindows(maps), 300);
  const Part part = PartOf(maps, 0, 300);
  writer.Append(part.windows, part.labels);
  writer.Commit();
  EXPECT_EQ(files(), std::vector<std::string>{"som.h5"});
  EXPECT_EQ(ReadSomFileMap(Path("som.h5"), "arm").windows, maps[0].windows);
}

}  // namespace
}  // namespace nicobench::datasets
