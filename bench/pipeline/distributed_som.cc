#include "bench/pipeline/distributed_som.h"

#include <algorithm>
#include <string>
#include <vector>

#include "bench/pipeline/stopwatch.h"
#include "core/common/check.h"
#include "core/distributed/byte_buffer.h"

namespace nicobench::pipeline {
namespace {

// Samples [begin, end) of rank `rank`: whole kBmuBlockSamples blocks, so that its GEMMs are
// the blocks one process multiplies.
std::pair<int, int> SampleShare(int n, int rank, int size) {
  const int blocks = (n + som::kBmuBlockSamples - 1) / som::kBmuBlockSamples;
  const auto [b0, b1] = ContiguousRange(blocks, rank, size);
  return {std::min<int>(n, static_cast<int>(b0) * som::kBmuBlockSamples),
          std::min<int>(n, static_cast<int>(b1) * som::kBmuBlockSamples)};
}

}  // namespace

som::BmuSearch RankSplitBmuSearch(const Communicator& world, CommunicationVolume* volume) {
  if (!world.distributed()) return som::BmuSearch(som::FindBmusInto);
  return [&world, volume](ConstRef<MatrixXf> codebook, ConstRef<VectorXf> squared_norms,
                          ConstRef<MatrixXf> samples, const Parallelism& parallelism, int* bmu,
                          int* second, float* distance) {
    const int n = static_cast<int>(samples.cols());
    const auto [begin, end] = SampleShare(n, world.rank(), world.size());
    som::FindBmusInto(codebook, squared_norms, samples.middleCols(begin, end - begin),
                      parallelism, bmu + begin, second != nullptr ? second + begin : nullptr,
                      distance != nullptr ? distance + begin : nullptr);
    const auto start = StageClock::now();
    ByteWriter local;
    const std::size_t count = static_cast<std::size_t>(end - begin);
    local.Put(bmu + begin, count);
    if (second != nullptr) local.Put(second + begin, count);
    if (distance != nullptr) local.Put(distance + begin, count);
    const std::vector<std::string> parts = world.AllGather(local.data());
    for (int r = 0; r < world.size(); ++r) {
      if (r == world.rank()) continue;
      const auto [b, e] = SampleShare(n, r, world.size());
      const std::size_t c = static_cast<std::size_t>(e - b);
      ByteReader in(parts[static_cast<std::size_t>(r)]);
      in.Get(bmu + b, c);
      if (second != nullptr) in.Get(second + b, c);
      if (distance != nullptr) in.Get(distance + b, c);
      NB_DEMAND(in.done());
    }
    if (volume != nullptr) {
      // Rank 0 receives every other part and sends all of them to each other rank; another
      // rank sends its part and receives all.
      std::size_t all = 0;
      for (const std::string& part : parts) all += part.size();
      volume->bytes += static_cast<std::int64_t>(
          world.is_root() ? (all - local.data().size()) +
                                all * static_cast<std::size_t>(world.size() - 1)
                          : local.data().size() + all);
      volume->seconds += SecondsSince(start);
    }
  };
}

}  // namespace nicobench::pipeline
