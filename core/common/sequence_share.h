// Where this process's part of one global sequence of items (for example the SOMs' training
// windows) lies, and how computations over the whole sequence combine the parts: by a fold
// in sequence order. One process holds the whole sequence (WholeSequence). Under mpirun each
// rank holds a contiguous part, the ranks in sequence order (bench/pipeline/rank_share.h).
// A computation that folds its items in sequence order, and passes its running state on
// with InOrder, gets one process's bits however the sequence is split.
//
//   double sum = 0;   // sequential, so the split cannot change the bits
//   share.InOrder({&sum, 1}, [&](std::span<double> s) { for (float x : mine) s[0] += x; });
#pragma once

#include <cstdint>
#include <functional>
#include <span>

namespace nicobench {

class SequenceShare {
 public:
  virtual ~SequenceShare() = default;
  // The global index of the first item held, and the items of all parts together.
  virtual std::int64_t first() const = 0;
  virtual std::int64_t total() const = 0;
  // `step` applied to `state` once for every part, in sequence order, each continuing from
  // the state the parts before it left; returns with the state after the last part. Every
  // holder of a part makes the same calls in the same order (a collective under mpirun);
  // `state` has the same length on all.
  virtual void InOrder(std::span<double> state,
                       const std::function<void(std::span<double>)>& step) const = 0;
  // Every part's `counts` summed, exactly (counts below 2^53), on every holder.
  void SumCounts(std::span<std::int64_t> counts) const;
};

// One process holding the whole sequence of `size` items.
class WholeSequence final : public SequenceShare {
 public:
  explicit WholeSequence(std::int64_t size) : size_(size) {}
  std::int64_t first() const override { return 0; }
  std::int64_t total() const override { return size_; }
  void InOrder(std::span<double> state,
               const std::function<void(std::span<double>)>& step) const override {
    step(state);
  }

 private:
  std::int64_t size_;
};

}  // namespace nicobench
