// The ranks of a data-parallel run: a thin wrapper over MPI_COMM_WORLD when nicobench is
// built with MPI (NICOBENCH_MPI) and started by a launcher (mpirun, srun), and a single
// rank otherwise. Without a launcher MPI is never initialised, so a plain run of an MPI
// build behaves exactly as the single-process build.
//
//   const Communicator& world = Communicator::World();
//   auto [begin, end] = ContiguousRange(blocks, world.rank(), world.size());
//   ... partials of blocks [begin, end), one after another ...
//   world.OrderedBlockSum(partials, block_size, sum);   // same bits for any rank count
//
// Every collective must be called by all ranks in the same order. Sums are never left to
// MPI_Reduce (whose order is unspecified): partials are gathered to rank 0, added there in
// a fixed order and broadcast, so the result does not depend on timing or rank count.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace nicobench {

class Communicator {
 public:
  // The world of this process, initialised on first call (MPI_Init_thread when built with
  // MPI and started by a launcher; a single rank otherwise). MPI_Finalize runs at exit.
  static const Communicator& World();

  // True when this binary was built with MPI (a launcher can give it more than one rank).
  static bool BuiltWithMpi();

  // The ranks of the same `color` (>= 0) as a communicator of their own, ranked in this
  // communicator's order (so this rank 0 is rank 0 of its part). Every rank must call it
  // (a collective). Abort still ends the whole job and names the rank in the world.
  Communicator Split(int color) const;

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool is_root() const { return rank_ == 0; }
  bool distributed() const { return size_ > 1; }

  // Element-wise sum of every rank's `values` (same length on every rank), added on rank 0
  // in rank order (((v0 + v1) + v2) + ...) and broadcast: every rank gets the same bits.
  void OrderedSum(std::span<double> values) const;
  void OrderedSum(std::span<std::int64_t> values) const;

  // Fold of blocks in global block order. `local_blocks` holds this rank's blocks of
  // `block_size` values one after another; the ranks' blocks, concatenated in rank order,
  // are the global sequence b_0, b_1, ... . `sum` (block_size values, every rank) receives
  // ((b_0 + b_1) + b_2) + ..., which is what one process folding the same blocks gets, bit
  // for bit, whatever the rank count. A rank may hold no blocks. At least one block overall.
  void OrderedBlockSum(std::span<const double> local_blocks, std::int64_t block_size,
                       std::span<double> sum) const;

  // A fold that travels through the ranks in rank order: rank 0 applies `step` to
  // `state`, sends it to rank 1, which applies its own `step` to what it received, and so
  // on; every rank returns with the last rank's state. A sequential computation over data
  // held in rank order (each rank continuing where the previous one stopped) so gives one
  // process's bits for any rank count. `state` has the same length on every rank.
  void InRankOrder(std::span<double> state,
                   const std::function<void(std::span<double>)>& step) const;
  // Every rank's bytes, on rank 0 in rank order (empty vector on the other ranks).
  std::vector<std::string> GatherToRoot(const std::string& local) const;
  // Every rank's bytes passed to `use` on rank 0, rank by rank in rank order, one received
  // at a time: rank 0 never holds more than its own part and one other (for example, to
  // write a file from parts too large to gather). `use` runs on rank 0 only.
  void StreamToRoot(const std::string& local,
                    const std::function<void(int rank, const std::string& bytes)>& use) const;
  // All-to-all: `to_each[r]` (one entry per rank) goes to rank r; returns what every rank
  // sent to this one, in rank order (the entry for itself included).
  std::vector<std::string> Exchange(const std::vector<std::string>& to_each) const;

  // Every rank's bytes, on every rank in rank order (gathered to rank 0 and broadcast).
  std::vector<std::string> AllGather(const std::string& local) const;

  // Rank `root`'s values or bytes replace every other rank's.
  void Broadcast(std::span<double> values, int root = 0) const;
  void Broadcast(std::string* bytes, int root = 0) const;

  // The logical AND of every rank's flag (e.g. "my shard file is readable"), on every rank.
  bool AllTrue(bool local) const;

  void Barrier() const;

  // Prints "error: rank R: <message>" (just "error: <message>" on a single rank) to stderr
  // and ends the whole job with `exit_code`: MPI_Abort, whose SIGTERM to the other ranks
  // lets their interrupt handlers remove temporary files; plain exit on a single rank.
  [[noreturn]] void Abort(const std::string& message, int exit_code) const;

 private:
  Communicator(int rank, int size, int world_rank, int world_size, std::shared_ptr<void> comm)
      : rank_(rank),
        size_(size),
        world_rank_(world_rank),
        world_size_(world_size),
        comm_(std::move(comm)) {}
  int rank_ = 0;
  int size_ = 1;
  int world_rank_ = 0;
  int world_size_ = 1;
  // The MPI_Comm of a Split part (null: MPI_COMM_WORLD); opaque here, so that this header
  // needs no mpi.h.
  std::shared_ptr<void> comm_;
};

// The contiguous share [begin, end) of `count` items for `rank` of `size`: the same split
// as `generate --shard rank/size` (count * rank / size .. count * (rank + 1) / size).
std::pair<std::int64_t, std::int64_t> ContiguousRange(std::int64_t count, int rank, int size);

// True when the process was started by an MPI launcher (mpirun, srun with PMI or PMIx):
// the environment variables they set (OMPI_COMM_WORLD_SIZE, PMIX_RANK, PMI_SIZE).
bool LaunchedByMpi();

}  // namespace nicobench
