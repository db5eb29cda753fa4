// Test helper: one process's sequence split into contiguous parts, each worked on by its own
// thread with a SequenceShare whose folds pass the state from part to part, in part order,
// as MPI ranks do (bench/pipeline/distributed_som.h). A computation over a share gives one
// process's bits for any split; these tests check it without MPI.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <map>
#include <mutex>
#include <span>
#include <thread>
#include <vector>

#include "core/common/sequence_share.h"

namespace nicobench::testing {

// Runs `work(part, share)` for the parts [bounds[p], bounds[p + 1]) of a sequence of
// bounds.back() items, all at once on threads of their own. Every part must make the same
// InOrder calls in the same order (a part that throws before a fold the others make leaves
// them waiting, as a rank would without MPI_Abort). The first exception of a part is
// rethrown.
inline void RunInParts(const std::vector<std::int64_t>& bounds,
                       const std::function<void(int part, const SequenceShare& share)>& work) {
  struct Round {
    int turn = 0;  // the part whose step runs next; == parts when the round is done
    std::vector<double> state;
  };
  struct Coordinator {
    std::mutex mutex;
    std::condition_variable changed;
    std::map<int, Round> rounds;
    int parts = 0;
  } coordinator;
  coordinator.parts = static_cast<int>(bounds.size()) - 1;

  class Part final : public SequenceShare {
   public:
    Part(Coordinator& c, int part, std::int64_t first, std::int64_t total)
        : c_(c), part_(part), first_(first), total_(total) {}
    std::int64_t first() const override { return first_; }
    std::int64_t total() const override { return total_; }
    void InOrder(std::span<double> state,
                 const std::function<void(std::span<double>)>& step) const override {
      const int round = calls_++;
      std::unique_lock lock(c_.mutex);
      Round& r = c_.rounds[round];
      c_.changed.wait(lock, [&] { return r.turn == part_; });
      if (part_ > 0) std::copy(r.state.begin(), r.state.end(), state.begin());
      lock.unlock();
      step(state);
      lock.lock();
      r.state.assign(state.begin(), state.end());
      ++r.turn;
      c_.changed.notify_all();
      c_.changed.wait(lock, [&] { return r.turn == c_.parts; });
      std::copy(r.state.begin(), r.state.end(), state.begin());
    }

   private:
    Coordinator& c_;
    int part_;
    std::int64_t first_, total_;
    mutable int calls_ = 0;
  };

  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(coordinator.parts));
  std::vector<std::thread> threads;
  for (int p = 0; p < coordinator.parts; ++p) {
    threads.emplace_back([&, p] {
      const Part share(coordinator, p, bounds[p], bounds.back());
      try {
        work(p, share);
      } catch (...) {
        errors[static_cast<std::size_t>(p)] = std::current_exception();
      }
    });
  }
  for (std::thread& t : threads) t.join();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

}  // namespace nicobench::testing
