#include "core/distributed/communicator.h"

#include <cstdlib>
#include <cstring>
#include <iostream>
#include <limits>
#include <memory>
#include <type_traits>

#include "core/common/check.h"

#ifdef NICOBENCH_HAVE_MPI
// The C API only: the deprecated C++ bindings would need libmpi_cxx.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

namespace nicobench {
namespace {

#ifdef NICOBENCH_HAVE_MPI
void FinalizeMpi() {
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized) MPI_Finalize();
}

// Sizes of our messages fit an int (MPI's count type): a partial is a few MB at most.
int CountOf(std::size_t n) {
  NB_DEMAND(n <= static_cast<std::size_t>(std::numeric_limits<int>::max()));
  return static_cast<int>(n);
}

// Every rank's `local` values concatenated in rank order on rank 0 (empty elsewhere).
// The MPI communicator behind a Communicator's handle (null: MPI_COMM_WORLD).
MPI_Comm CommOf(const void* handle) {
  return handle == nullptr ? MPI_COMM_WORLD : *static_cast<const MPI_Comm*>(handle);
}

template <typename T>
std::vector<T> GatherVarying(std::span<const T> local, MPI_Datatype type, int rank, int size,
                             MPI_Comm comm) {
  const int n = CountOf(local.size());
  std::vector<int> counts(rank == 0 ? size : 0), offsets(rank == 0 ? size : 0);
  MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm);
  std::vector<T> all;
  if (rank == 0) {
    std::size_t total = 0;
    for (int r = 0; r < size; ++r) {
      offsets[r] = CountOf(total);
      total += static_cast<std::size_t>(counts[r]);
    }
    all.resize(total);
  }
  MPI_Gatherv(local.data(), n, type, all.data(), counts.data(), offsets.data(), type, 0, comm);
  return all;
}
#endif

// Rank 0's fold of `size` equal-length vectors laid end to end, in rank order.
template <typename T>
void FoldInto(const std::vector<T>& all, std::span<T> out, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) out[i] = all[i];
  for (std::size_t offset = n; offset < all.size(); offset += n) {
    for (std::size_t i = 0; i < n; ++i) out[i] += all[offset + i];
  }
}

template <typename T>
void OrderedSumImpl(std::span<T> values, [[maybe_unused]] int rank, int size,
                    [[maybe_unused]] const void* handle) {
  if (size == 1) return;
#ifdef NICOBENCH_HAVE_MPI
  const MPI_Datatype type = std::is_same_v<T, double> ? MPI_DOUBLE : MPI_INT64_T;
  const MPI_Comm comm = CommOf(handle);
  const std::vector<T> all =
      GatherVarying(std::span<const T>(values.data(), values.size()), type, rank, size, comm);
  if (rank == 0) {
    NB_DEMAND(all.size() == values.size() * static_cast<std::size_t>(size));
    FoldInto(all, values, values.size());
  }
  MPI_Bcast(values.data(), CountOf(values.size()), type, 0, comm);
#endif
}

}  // namespace

bool LaunchedByMpi() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE", "PMI_RANK"}) {
    if (std::getenv(name) != nullptr) return true;
  }
  return false;
}

bool Communicator::BuiltWithMpi() {
#ifdef NICOBENCH_HAVE_MPI
  return true;
#else
  return false;
#endif
}

const Communicator& Communicator::World() {
  static const Communicator world = [] {
#ifdef NICOBENCH_HAVE_MPI
    if (LaunchedByMpi()) {
      // Only the main thread calls MPI; OpenMP threads never do.
      int provided = 0;
      MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
      std::atexit(FinalizeMpi);
      int rank = 0, size = 1;
      MPI_Comm_rank(MPI_COMM_WORLD, &rank);
      MPI_Comm_size(MPI_COMM_WORLD, &size);
      return Communicator(rank, size, rank, size, nullptr);
    }
#endif
    return Communicator(0, 1, 0, 1, nullptr);
  }();
  return world;
}

Communicator Communicator::Split(int color) const {
  NB_DEMAND(color >= 0);
#ifdef NICOBENCH_HAVE_MPI
  if (size_ > 1) {
    // Ranks keep their order inside a part (key = rank), so rank 0 of the world is rank 0
    // of its part. The handle frees the communicator unless MPI is already finalised.
    std::shared_ptr<MPI_Comm> comm(new MPI_Comm(MPI_COMM_NULL), [](MPI_Comm* c) {
      int finalized = 0;
      MPI_Finalized(&finalized);
      if (!finalized && *c != MPI_COMM_NULL) MPI_Comm_free(c);
      delete c;
    });
    MPI_Comm_split(CommOf(comm_.get()), color, rank_, comm.get());
    int rank = 0, size = 1;
    MPI_Comm_rank(*comm, &rank);
    MPI_Comm_size(*comm, &size);
    return Communicator(rank, size, world_rank_, world_size_, std::move(comm));
  }
#endif
  return Communicator(0, 1, world_rank_, world_size_, nullptr);
}

void Communicator::OrderedSum(std::span<double> values) const {
  OrderedSumImpl(values, rank_, size_, comm_.get());
}

void Communicator::OrderedSum(std::span<std::int64_t> values) const {
  OrderedSumImpl(values, rank_, size_, comm_.get());
}

void Communicator::OrderedBlockSum(std::span<const double> local_blocks, std::int64_t block_size,
                                   std::span<double> sum) const {
  const auto n = static_cast<std::size_t>(block_size);
  NB_DEMAND(block_size >= 1 && sum.size() == n && local_blocks.size() % n == 0);
  std::vector<double> all;
#ifdef NICOBENCH_HAVE_MPI
  if (size_ > 1) all = GatherVarying(local_blocks, MPI_DOUBLE, rank_, size_, CommOf(comm_.get()));
#endif
  if (size_ == 1) all.assign(local_blocks.begin(), local_blocks.end());
  if (rank_ == 0) {
    NB_DEMAND(!all.empty());
    FoldInto(all, sum, n);
  }
  Broadcast(sum, 0);
}

std::vector<std::string> Communicator::GatherToRoot(const std::string& local) const {
  if (size_ == 1) return {local};
  std::vector<std::string> parts;
#ifdef NICOBENCH_HAVE_MPI
  // The lengths first (to split the concatenation), then the bytes.
  const std::int64_t n = static_cast<std::int64_t>(local.size());
  const std::vector<std::int64_t> lengths = GatherVarying(
      std::span<const std::int64_t>(&n, 1), MPI_INT64_T, rank_, size_, CommOf(comm_.get()));
  const std::vector<char> all = GatherVarying(std::span<const char>(local.data(), local.size()),
                                              MPI_CHAR, rank_, size_, CommOf(comm_.get()));
  std::size_t offset = 0;
  for (const std::int64_t length : lengths) {
    parts.emplace_back(all.data() + offset, static_cast<std::size_t>(length));
    offset += static_cast<std::size_t>(length);
  }
#endif
  return parts;
}

void Communicator::InRankOrder(std::span<double> state,
                               const std::function<void(std::span<double>)>& step) const {
  if (size_ == 1) {
    step(state);
    return;
  }
#ifdef NICOBENCH_HAVE_MPI
  constexpr int kTag = 31;
  const MPI_Comm comm = CommOf(comm_.get());
  const int n = CountOf(state.size());
  if (rank_ > 0) MPI_Recv(state.data(), n, MPI_DOUBLE, rank_ - 1, kTag, comm, MPI_STATUS_IGNORE);
  step(state);
  if (rank_ + 1 < size_) MPI_Send(state.data(), n, MPI_DOUBLE, rank_ + 1, kTag, comm);
  MPI_Bcast(state.data(), n, MPI_DOUBLE, size_ - 1, comm);
#endif
}

void Communicator::StreamToRoot(
    const std::string& local,
    const std::function<void(int rank, const std::string& bytes)>& use) const {
  if (rank_ == 0) use(0, local);
  if (size_ == 1) return;
#ifdef NICOBENCH_HAVE_MPI
  constexpr int kTag = 32;
  const MPI_Comm comm = CommOf(comm_.get());
  // One rank after another: a rank sends only when rank 0 asks, so the parts do not all
  // arrive at once.
  if (rank_ == 0) {
    std::string part;
    for (int r = 1; r < size_; ++r) {
      const char ready = 1;
      MPI_Send(&ready, 1, MPI_CHAR, r, kTag, comm);
      std::uint64_t n = 0;
      MPI_Recv(&n, 1, MPI_UINT64_T, r, kTag, comm, MPI_STATUS_IGNORE);
      part.resize(n);
      MPI_Recv(part.data(), CountOf(n), MPI_CHAR, r, kTag, comm, MPI_STATUS_IGNORE);
      use(r, part);
    }
  } else {
    char ready = 0;
    MPI_Recv(&ready, 1, MPI_CHAR, 0, kTag, comm, MPI_STATUS_IGNORE);
    const std::uint64_t n = local.size();
    MPI_Send(&n, 1, MPI_UINT64_T, 0, kTag, comm);
    MPI_Send(local.data(), CountOf(n), MPI_CHAR, 0, kTag, comm);
  }
#endif
}

std::vector<std::string> Communicator::Exchange(const std::vector<std::string>& to_each) const {
  NB_DEMAND(to_each.size() == static_cast<std::size_t>(size_));
  if (size_ == 1) return to_each;
  std::vector<std::string> received(static_cast<std::size_t>(size_));
#ifdef NICOBENCH_HAVE_MPI
  const MPI_Comm comm = CommOf(comm_.get());
  std::vector<std::int64_t> send_lengths(static_cast<std::size_t>(size_));
  std::vector<std::int64_t> receive_lengths(static_cast<std::size_t>(size_));
  for (int r = 0; r < size_; ++r) send_lengths[r] = static_cast<std::int64_t>(to_each[r].size());
  MPI_Alltoall(send_lengths.data(), 1, MPI_INT64_T, receive_lengths.data(), 1, MPI_INT64_T, comm);
  std::string send, receive;
  std::vector<int> send_counts(size_), send_offsets(size_), receive_counts(size_),
      receive_offsets(size_);
  for (int r = 0; r < size_; ++r) {
    send_offsets[r] = CountOf(send.size());
    send_counts[r] = CountOf(to_each[r].size());
    send += to_each[r];
    receive_offsets[r] = r == 0 ? 0
                                : CountOf(static_cast<std::size_t>(receive_offsets[r - 1]) +
                                          static_cast<std::size_t>(receive_counts[r - 1]));
    receive_counts[r] = CountOf(static_cast<std::size_t>(receive_lengths[r]));
  }
  receive.resize(static_cast<std::size_t>(receive_offsets[size_ - 1]) +
                 static_cast<std::size_t>(receive_counts[size_ - 1]));
  MPI_Alltoallv(send.data(), send_counts.data(), send_offsets.data(), MPI_CHAR, receive.data(),
                receive_counts.data(), receive_offsets.data(), MPI_CHAR, comm);
  for (int r = 0; r < size_; ++r) {
    received[r].assign(receive.data() + receive_offsets[r],
                       static_cast<std::size_t>(receive_counts[r]));
  }
#endif
  return received;
}

std::vector<std::string> Communicator::AllGather(const std::string& local) const {
  if (size_ == 1) return {local};
  std::vector<std::string> parts = GatherToRoot(local);
  // Rank 0 sends the lengths and the concatenation in one message.
  std::string packed;
  if (rank_ == 0) {
    for (const std::string& part : parts) {
      const std::uint64_t n = part.size();
      packed.append(reinterpret_cast<const char*>(&n), sizeof(n));
    }
    for (const std::string& part : parts) packed += part;
  }
  Broadcast(&packed);
  if (rank_ != 0) {
    NB_DEMAND(packed.size() >= sizeof(std::uint64_t) * static_cast<std::size_t>(size_));
    std::size_t offset = sizeof(std::uint64_t) * static_cast<std::size_t>(size_);
    for (int r = 0; r < size_; ++r) {
      std::uint64_t n = 0;
      std::memcpy(&n, packed.data() + sizeof(n) * static_cast<std::size_t>(r), sizeof(n));
      NB_DEMAND(offset + n <= packed.size());
      parts.emplace_back(packed.data() + offset, n);
      offset += n;
    }
  }
  return parts;
}

void Communicator::Broadcast([[maybe_unused]] std::span<double> values,
                             [[maybe_unused]] int root) const {
#ifdef NICOBENCH_HAVE_MPI
  if (size_ > 1) {
    MPI_Bcast(values.data(), CountOf(values.size()), MPI_DOUBLE, root, CommOf(comm_.get()));
  }
#endif
}

void Communicator::Broadcast([[maybe_unused]] std::string* bytes, [[maybe_unused]] int root) const {
#ifdef NICOBENCH_HAVE_MPI
  if (size_ == 1) return;
  std::uint64_t n = bytes->size();
  const MPI_Comm comm = CommOf(comm_.get());
  MPI_Bcast(&n, 1, MPI_UINT64_T, root, comm);
  bytes->resize(n);
  MPI_Bcast(bytes->data(), CountOf(n), MPI_CHAR, root, comm);
#endif
}

bool Communicator::AllTrue(bool local) const {
  int value = local ? 1 : 0;
#ifdef NICOBENCH_HAVE_MPI
  if (size_ > 1) {
    MPI_Allreduce(MPI_IN_PLACE, &value, 1, MPI_INT, MPI_LAND, CommOf(comm_.get()));
  }
#endif
  return value != 0;
}

void Communicator::Barrier() const {
#ifdef NICOBENCH_HAVE_MPI
  if (size_ > 1) MPI_Barrier(CommOf(comm_.get()));
#endif
}

void Communicator::Abort(const std::string& message, int exit_code) const {
  if (world_size_ > 1) {
    // One write of the whole line: the launcher forwards every rank's stderr, and pieces
    // written apart can be interleaved with its own abort message.
    const std::string line = "error: rank " + std::to_string(world_rank_) + ": " + message + "\n";
    std::cerr.write(line.data(), static_cast<std::streamsize>(line.size()));
    std::cerr.flush();
#ifdef NICOBENCH_HAVE_MPI
    MPI_Abort(MPI_COMM_WORLD, exit_code);
#endif
  } else {
    std::cerr << "error: " << message << std::endl;
  }
  std::exit(exit_code);
}

std::pair<std::int64_t, std::int64_t> ContiguousRange(std::int64_t count, int rank, int size) {
  NB_DEMAND(count >= 0 && size >= 1 && rank >= 0 && rank < size);
  return {count * rank / size, count * (rank + 1) / size};
}

}  // namespace nicobench
