#include "datasets/ik_model_file.h"

#include <gtest/gtest.h>

#include <fstream>

#include "core/common/check.h"
#include "datasets/hdf5_file.h"
#include "sim/control/ik_network_cache.h"
#include "tests/datasets/test_directory.h"

namespace nicobench::datasets {
namespace {

class IkModelFileTest : public testing::TempDirTest {};

sim::IkTrainingOptions Tiny() {
  sim::IkTrainingOptions o;
  o.seed = 5;
  o.training_samples = 800;
  o.held_out_samples = 20;
  o.hidden = {16, 8};
  o.epochs = 2;
  o.batch_size = 100;
  return o;
}

void ExpectSameNetwork(const sim::IkNetwork& a, const sim::IkNetwork& b) {
  ASSERT_EQ(a.layers.size(), b.layers.size());
  for (std::size_t l = 0; l < a.layers.size(); ++l) {
    EXPECT_TRUE(a.layers[l].weights == b.layers[l].weights);
    EXPECT_TRUE(a.layers[l].bias == b.layers[l].bias);
  }
  EXPECT_TRUE(a.input_mean == b.input_mean);
  EXPECT_TRUE(a.input_scale == b.input_scale);
  EXPECT_TRUE(a.output_mean == b.output_mean);
  EXPECT_TRUE(a.output_scale == b.output_scale);
}

TEST_F(IkModelFileTest, RoundTripKeepsWeightsOptionsAndReport) {
  const sim::TrainedIkNetwork m =
      sim::TrainIkNetwork(sim::DefaultRobotModel(), Tiny(), Parallelism(1));
  WriteIkModel(Path("ik.h5"), m);
  EXPECT_FALSE(std::filesystem::exists(Path("ik.h5.tmp")));
  const sim::TrainedIkNetwork r = ReadIkModel(Path("ik.h5"));
  ExpectSameNetwork(m.network, r.network);
  EXPECT_EQ(sim::DescribeIkTrainingOptions(r.options), sim::DescribeIkTrainingOptions(m.options));
  EXPECT_EQ(r.kinematics_hash, m.kinematics_hash);
  EXPECT_EQ(r.report.held_out_poses, 20);
  EXPECT_EQ(r.report.network_position_m.p90, m.report.network_position_m.p90);
  EXPECT_EQ(r.report.refined_orientation_rad.max, m.report.refined_orientation_rad.max);
  EXPECT_EQ(r.report.dls_converged_fraction, m.report.dls_converged_fraction);
  EXPECT_EQ(r.report.training_seconds, m.report.training_seconds);
  EXPECT_EQ(sim::IkNetworkHash(r.network), sim::IkNetworkHash(m.network));
}

TEST_F(IkModelFileTest, CorruptFilesGiveAClearError) {
  {
    std::ofstream out(Path("garbage.h5"));
    out << "not an HDF5 file";
  }
  try {
    ReadIkModel(Path("garbage.h5"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("garbage.h5"), std::string::npos) << e.what();
  }
  // The cache refuses to overwrite it, and says what to do.
  try {
    sim::LoadOrTrainIkNetwork(sim::DefaultRobotModel(), Tiny(), Path("garbage.h5"), Parallelism(1));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("delete it to retrain"), std::string::npos) << e.what();
  }
  // A valid HDF5 file whose weights were damaged (a layer of the wrong shape).
  const sim::TrainedIkNetwork m =
      sim::TrainIkNetwork(sim::DefaultRobotModel(), Tiny(), Parallelism(1));
  WriteIkModel(Path("ik.h5"), m);
  {
    h5::File f = h5::File::OpenReadWrite(Path("ik.h5"));
    H5Ldelete(f.id(), "/layers/1/bias", H5P_DEFAULT);
    h5::Write1D<float>(f, "/layers/1/bias", std::vector<float>(3, 0.0f));
    f.Close();
  }
  try {
    ReadIkModel(Path("ik.h5"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("layer 1"), std::string::npos) << e.what();
  }
  // A file of another format.
  WriteIkModel(Path("other.h5"), m);
  {
    h5::File f = h5::File::OpenReadWrite(Path("other.h5"));
    h5::WriteStringAttribute(f, "/", "format", "nicobench-esn-model");
    f.Close();
  }
  EXPECT_THROW(ReadIkModel(Path("other.h5")), InputError);
}

TEST_F(IkModelFileTest, CacheReusesAMatchingFileAndRetrainsAStaleOne) {
  const sim::RobotModel& model = sim::DefaultRobotModel();
  const auto first = sim::LoadOrTrainIkNetwork(model, Tiny(), Path("cache/ik.h5"), Parallelism(1));
  EXPECT_TRUE(first.trained);
  const auto second = sim::LoadOrTrainIkNetwork(model, Tiny(), Path("cache/ik.h5"), Parallelism(2));
  EXPECT_FALSE(second.trained);
  ExpectSameNetwork(first.model.network, second.model.network);
  sim::IkTrainingOptions other = Tiny();
  other.epochs = 3;
  const auto third = sim::LoadOrTrainIkNetwork(model, other, Path("cache/ik.h5"), Parallelism(1));
  EXPECT_TRUE(third.trained);
  EXPECT_EQ(ReadIkModel(Path("cache/ik.h5")).options.epochs, 3);
  // The code that trained a cache names it: another build's cache is retrained (other code
  // may train other weights from the same seed), and an unknown tree ("": uncommitted
  // changes) trusts it.
  const std::filesystem::path tree = Path("tree/ik.h5");
  EXPECT_TRUE(sim::LoadOrTrainIkNetwork(model, Tiny(), tree, Parallelism(1), "tree-a").trained);
  EXPECT_EQ(ReadIkModel(tree).source_tree, "tree-a");
  EXPECT_FALSE(sim::LoadOrTrainIkNetwork(model, Tiny(), tree, Parallelism(1), "tree-a").trained);
  EXPECT_FALSE(sim::LoadOrTrainIkNetwork(model, Tiny(), tree, Parallelism(1), "").trained);
  EXPECT_TRUE(sim::LoadOrTrainIkNetwork(model, Tiny(), tree, Parallelism(1), "tree-b").trained);
  EXPECT_EQ(ReadIkModel(tree).source_tree, "tree-b");
  // A cache of another file format version (an older nicobench) is retrained, not refused.
  {
    h5::File f = h5::File::OpenReadWrite(Path("cache/ik.h5"));
    h5::WriteIntAttribute(f, "/", "format_version", kIkModelFormatVersion - 1);
    f.Close();
  }
  EXPECT_THROW(ReadIkModel(Path("cache/ik.h5")), InputError);
  const auto fourth = sim::LoadOrTrainIkNetwork(model, other, Path("cache/ik.h5"), Parallelism(1));
  EXPECT_TRUE(fourth.trained);
  EXPECT_EQ(ReadIkModelFormatVersion(Path("cache/ik.h5")), kIkModelFormatVersion);
  // A cache from before format 3 (HDF5's oldest format, no metadata checksums) is not read
  // but retrained, not refused.
  {
    const hid_t id = H5Fcreate(Path("cache/ik.h5").c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    ASSERT_GE(id, 0);
    H5Fclose(id);
  }
  EXPECT_EQ(ReadIkModelFormatVersion(Path("cache/ik.h5")), 0);
  const auto fifth = sim::LoadOrTrainIkNetwork(model, other, Path("cache/ik.h5"), Parallelism(1));
  EXPECT_TRUE(fifth.trained);
  EXPECT_EQ(ReadIkModelFormatVersion(Path("cache/ik.h5")), kIkModelFormatVersion);
}

}  // namespace
}  // namespace nicobench::datasets
