#include "core/distributed/communicator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace nicobench {
namespace {

// Partials of very different magnitudes, so that the order of addition changes the bits.
std::vector<double> BlockPartials(int blocks, int block_size) {
  std::vector<double> partials(static_cast<size_t>(blocks * block_size));
  for (int b = 0; b < blocks; ++b) {
    for (int i = 0; i < block_size; ++i) {
      partials[b * block_size + i] =
          std::ldexp(1.0 + 0.1 * (b + 1) / (i + 3), (b * 17 + i * 5) % 60 - 30) *
          ((b + i) % 3 == 0 ? -1.0 : 1.0);
    }
  }
  return partials;
}

std::vector<double> FoldInOrder(const std::vector<double>& partials, int block_size, bool reverse) {
  const int blocks = static_cast<int>(partials.size()) / block_size;
  std::vector<double> sum(block_size, 0.0);
  for (int k = 0; k < blocks; ++k) {
    const int b = reverse ? blocks - 1 - k : k;
    for (int i = 0; i < block_size; ++i) {
      sum[i] = k == 0 ? partials[b * block_size + i] : sum[i] + partials[b * block_size + i];
    }
  }
  return sum;
}

bool SameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

TEST(CommunicatorTest, HasTheRanksTheLauncherStarted) {
  const Communicator& world = Communicator::World();
  const char* expected = std::getenv("NICOBENCH_EXPECT_RANKS");
  EXPECT_EQ(world.size(), expected != nullptr ? std::atoi(expected) : 1);
  EXPECT_GE(world.rank(), 0);
  EXPECT_LT(world.rank(), world.size());
  EXPECT_EQ(world.is_root(), world.rank() == 0);
  if (world.distributed()) {
    EXPECT_TRUE(Communicator::BuiltWithMpi());
  }
}

TEST(CommunicatorTest, ContiguousRangesTileTheItemsLikeShards) {
  for (int size : {1, 2, 3, 7}) {
    std::int64_t next = 0;
    for (int rank = 0; rank < size; ++rank) {
      const auto [begin, end] = ContiguousRange(100, rank, size);
      EXPECT_EQ(begin, next);
      EXPECT_EQ(begin, 100 * rank / size);
      EXPECT_LE(end - begin, 100 / size + 1);
      next = end;
    }
    EXPECT_EQ(next, 100);
  }
}

TEST(CommunicatorTest, OrderedBlockSumHasTheBitsOfOneProcessForAnyRankCount) {
  const Communicator& world = Communicator::World();
  constexpr int kBlocks = 12, kBlockSize = 5;
  const std::vector<double> partials = BlockPartials(kBlocks, kBlockSize);
  // The fixture can tell orders apart: reversed, the fold gives other bits.
  const std::vector<double> serial = FoldInOrder(partials, kBlockSize, false);
  ASSERT_FALSE(SameBits(serial, FoldInOrder(partials, kBlockSize, true)));

  const auto [begin, end] = ContiguousRange(kBlocks, world.rank(), world.size());
  const std::span<const double> local(partials.data() + begin * kBlockSize,
                                      static_cast<size_t>((end - begin) * kBlockSize));
  std::vector<double> sum(kBlockSize, -1.0);
  world.OrderedBlockSum(local, kBlockSize, sum);
  EXPECT_TRUE(SameBits(sum, serial));
}

TEST(CommunicatorTest, OrderedBlockSumAcceptsRanksWithoutBlocks) {
  const Communicator& world = Communicator::World();
  // Only rank 0 holds blocks (two of them).
  const std::vector<double> partials = BlockPartials(2, 3);
  std::vector<double> sum(3);
  world.OrderedBlockSum(
      world.is_root() ? std::span<const double>(partials) : std::span<const double>(), 3, sum);
  EXPECT_TRUE(SameBits(sum, FoldInOrder(partials, 3, false)));
}

TEST(CommunicatorTest, OrderedSumAddsTheRanksInRankOrder) {
  const Communicator& world = Communicator::World();
  const std::vector<double> all = BlockPartials(world.size(), 4);
  std::vector<double> mine(all.begin() + world.rank() * 4, all.begin() + world.rank() * 4 + 4);
  world.OrderedSum(mine);
  EXPECT_TRUE(SameBits(mine, FoldInOrder(all, 4, false)));

  std::vector<std::int64_t> counts = {world.rank() + 1, 10};
  world.OrderedSum(std::span<std::int64_t>(counts));
  EXPECT_EQ(counts[0], world.size() * (world.size() + 1) / 2);
  EXPECT_EQ(counts[1], 10 * world.size());
}

TEST(CommunicatorTest, GathersStringsToRootInRankOrder) {
  const Communicator& world = Communicator::World();
  // Lengths differ by rank, one is empty.
  const std::string local = world.rank() == 1 ? "" : "rank" + std::string(world.rank() + 1, '*');
  const std::vector<std::string> parts = world.GatherToRoot(local);
  if (!world.is_root()) {
    EXPECT_TRUE(parts.empty());
    return;
  }
  ASSERT_EQ(static_cast<int>(parts.size()), world.size());
  for (int r = 0; r < world.size(); ++r) {
    EXPECT_EQ(parts[r], r == 1 ? "" : "rank" + std::string(r + 1, '*'));
  }
}

TEST(CommunicatorTest, AllGatherGivesEveryRankTheStringsInRankOrder) {
  const Communicator& world = Communicator::World();
  const std::string local =
      world.rank() == 1 ? "" : std::string("r\0", 2) + std::string(world.rank() + 2, 'x');
  const std::vector<std::string> parts = world.AllGather(local);
  ASSERT_EQ(static_cast<int>(parts.size()), world.size());
  for (int r = 0; r < world.size(); ++r) {
    EXPECT_EQ(parts[r], r == 1 ? "" : std::string("r\0", 2) + std::string(r + 2, 'x'));
  }
}

TEST(CommunicatorTest, BroadcastsRootsValuesAndBytes) {
  const Communicator& world = Communicator::World();
  std::string text = world.is_root() ? std::string("from root\0with a zero", 21) : "other";
  world.Broadcast(&text);
  EXPECT_EQ(text, std::string("from root\0with a zero", 21));
  std::vector<double> values = {world.is_root() ? 0.1 : 7.0, -3.0};
  world.Broadcast(values);
  EXPECT_EQ(values[0], 0.1);
}

TEST(CommunicatorTest, SplitGivesEachColourItsRanksInOrder) {
  const Communicator& world = Communicator::World();
  // Colour 0: ranks 0, 2, 4, ...; colour 1: the odd ranks.
  const int colour = world.rank() % 2;
  const Communicator part = world.Split(colour);
  const int expected_size = (world.size() - colour + 1) / 2;
  EXPECT_EQ(part.size(), expected_size);
  EXPECT_EQ(part.rank(), world.rank() / 2);
  EXPECT_EQ(part.is_root(), world.rank() < 2);
  // Collectives stay inside the part: the sum of the part's world ranks, on every member.
  std::vector<std::int64_t> ranks = {world.rank()};
  part.OrderedSum(std::span<std::int64_t>(ranks));
  std::int64_t expected = 0;
  for (int r = colour; r < world.size(); r += 2) expected += r;
  EXPECT_EQ(ranks[0], expected);
  const std::vector<std::string> names = part.AllGather(std::to_string(world.rank()));
  ASSERT_EQ(static_cast<int>(names.size()), expected_size);
  for (int k = 0; k < expected_size; ++k) EXPECT_EQ(names[k], std::to_string(colour + 2 * k));
  // A part of one colour is the whole world again.
  const Communicator whole = world.Split(0);
  EXPECT_EQ(whole.size(), world.size());
  EXPECT_EQ(whole.rank(), world.rank());
}

TEST(CommunicatorTest, InRankOrderContinuesTheStateOfTheRanksBefore) {
  // Each rank folds its own values of a global sequence into a running sum whose bits depend
  // on the order: every rank must end with the sequential sum of one process.
  const Communicator& world = Communicator::World();
  const std::vector<double> values = BlockPartials(12, 1);
  std::vector<double> expected = {0.0, 0.0};
  for (double v : values) {
    expected[0] += v;
    expected[1] = expected[1] * 0.5 + v;
  }
  const auto [begin, end] =
      ContiguousRange(static_cast<std::int64_t>(values.size()), world.rank(), world.size());
  std::vector<double> state = {0.0, 0.0};
  int calls = 0;
  world.InRankOrder(state, [&](std::span<double> s) {
    ++calls;
    for (std::int64_t i = begin; i < end; ++i) {
      s[0] += values[static_cast<std::size_t>(i)];
      s[1] = s[1] * 0.5 + values[static_cast<std::size_t>(i)];
    }
  });
  EXPECT_EQ(calls, 1);
  EXPECT_TRUE(SameBits(state, expected));
}

TEST(CommunicatorTest, StreamToRootHandsRootEveryPartInRankOrder) {
  const Communicator& world = Communicator::World();
  std::vector<std::string> seen;
  std::vector<int> ranks;
  world.StreamToRoot(std::string(static_cast<std::size_t>(world.rank()) * 3, 'a' + world.rank()),
                     [&](int rank, const std::string& bytes) {
                       ranks.push_back(rank);
                       seen.push_back(bytes);
                     });
  if (!world.is_root()) {
    EXPECT_TRUE(seen.empty());
    return;
  }
  ASSERT_EQ(static_cast<int>(seen.size()), world.size());
  for (int r = 0; r < world.size(); ++r) {
    EXPECT_EQ(ranks[r], r);
    EXPECT_EQ(seen[r], std::string(static_cast<std::size_t>(r) * 3, 'a' + r));
  }
}

TEST(CommunicatorTest, ExchangeDeliversEachRankWhatEveryRankSentIt) {
  const Communicator& world = Communicator::World();
  std::vector<std::string> to_each;
  for (int r = 0; r < world.size(); ++r) {
    // Empty for some pairs: a rank may send nothing to another.
    to_each.push_back((world.rank() + r) % 2 == 0 && world.size() > 1
                          ? std::string()
                          : std::to_string(world.rank()) + ">" + std::to_string(r));
  }
  const std::vector<std::string> received = world.Exchange(to_each);
  ASSERT_EQ(static_cast<int>(received.size()), world.size());
  for (int r = 0; r < world.size(); ++r) {
    const std::string expected = (r + world.rank()) % 2 == 0 && world.size() > 1
                                     ? std::string()
                                     : std::to_string(r) + ">" + std::to_string(world.rank());
    EXPECT_EQ(received[r], expected);
  }
}

TEST(CommunicatorTest, AllTrueIsFalseWhenAnyRankSaysNo) {
  const Communicator& world = Communicator::World();
  EXPECT_TRUE(world.AllTrue(true));
  EXPECT_EQ(world.AllTrue(world.rank() != world.size() - 1), false);
  world.Barrier();
}

}  // namespace
}  // namespace nicobench
