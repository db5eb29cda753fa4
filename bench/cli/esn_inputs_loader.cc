#include "bench/cli/esn_inputs_loader.h"

#include "bench/pipeline/distributed_esn.h"
#include "datasets/schema.h"
#include "datasets/som_file.h"

namespace nicobench::cli {
namespace {

// One map of som.h5 (datasets/som_file.h) as the ESN needs it: codebook and z-score
// statistics.
esn::SomCodebook EsnCodebook(const datasets::StoredSom& stored, const std::string& where) {
  esn::SomCodebook s = pipeline::CodebookOf(stored.map, stored.zscore_mean, stored.zscore_std);
  esn::ValidateSomCodebook(s, where);
  return s;
}

// The maps and the column layout of their features (no trial steps yet).
pipeline::EsnInputs LoadMaps(const std::filesystem::path& som_path, esn::MapWidths* widths) {
  pipeline::EsnInputs inputs;
  const datasets::StoredSom arm_map = datasets::ReadSomFileMap(som_path, "arm");
  const datasets::StoredSom hand_map = datasets::ReadSomFileMap(som_path, "hand");
  inputs.arm = EsnCodebook(arm_map, som_path.string() + ": /arm");
  inputs.hand = EsnCodebook(hand_map, som_path.string() + ": /hand");
  if (widths != nullptr) *widths = {arm_map.map.grid().cols(), hand_map.map.grid().cols()};
  pipeline::EsnColumnLayout& layout = inputs.layout;
  layout.arm_names = arm_map.feature_names;
  layout.hand_names = hand_map.feature_names;
  for (const std::string& name : layout.arm_names) layout.arm.push_back(ColumnIndex(name));
  for (const std::string& name : layout.hand_names) layout.hand.push_back(ColumnIndex(name));
  layout.distance = ColumnIndex("palm_object_distance");
  layout.contact = ColumnIndex("object_contact");
  return inputs;
}

}  // namespace

pipeline::EsnInputs LoadEsnInputs(const Dataset& dataset, const std::filesystem::path& som_path,
                                  int stride, esn::MapWidths* widths) {
  pipeline::EsnInputs inputs = LoadMaps(som_path, widths);
  inputs.trials = pipeline::ExtractDatasetTrialSteps(dataset, inputs.layout, stride);
  return inputs;
}

pipeline::EsnInputs LoadEsnInputs(const std::filesystem::path& dataset,
                                  const std::filesystem::path& som_path, int stride,
                                  const Parallelism& parallelism, const Communicator& world,
                                  pipeline::CommunicationVolume* volume, esn::MapWidths* widths) {
  if (!world.distributed()) return LoadEsnInputs(ReadDataset(dataset), som_path, stride, widths);
  pipeline::EsnInputs inputs = LoadMaps(som_path, widths);
  inputs.trials = pipeline::ReadTrialStepsDistributed(dataset, inputs.layout, stride, parallelism,
                                                      world, volume);
  return inputs;
}

}  // namespace nicobench::cli
