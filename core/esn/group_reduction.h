// Per-group partial sums merged in group order, with the partials' memory reused.
//
// The lockstep passes give every group (state_collection.h) its own accumulator and merge
// them in group order, so that the sums do not depend on the thread count. Holding all of
// them at once costs one X^T X per group (8 MB each at N = 1,000), every one a fresh
// allocation whose pages the kernel faults in and zeroes. Here a finished group is merged
// as soon as every group before it is, and its accumulator is reset and handed to a later
// group: the total is the same ((g0 + g1) + g2) + ... bit for bit, with about one partial
// per thread alive.
#pragma once

#include <memory>
#include <mutex>
#include <utility>
#include <vector>

#include "core/common/check.h"
#include "core/common/parallelism.h"

namespace nicobench::esn {

// Acc has Merge(Acc&) (this += other) and Reset() (back to a new accumulator's state).
// make() returns a new empty Acc; body(g, acc) adds group g's samples to acc (and flushes).
// @pre groups >= 1.
template <class Acc, class Make, class Body>
Acc ReduceGroupsInOrder(int groups, const Parallelism& parallelism, const Make& make,
                        const Body& body) {
  NB_DEMAND(groups >= 1);
  std::mutex mutex;
  std::vector<std::unique_ptr<Acc>> finished(groups);
  std::vector<std::unique_ptr<Acc>> spare;
  std::unique_ptr<Acc> total;
  int merged = 0;  // groups [0, merged) are in `total`
#pragma omp parallel for schedule(dynamic, 1) num_threads(parallelism.num_threads())
  for (int g = 0; g < groups; ++g) {
    std::unique_ptr<Acc> acc;
    {
      const std::lock_guard<std::mutex> lock(mutex);
      if (!spare.empty()) {
        acc = std::move(spare.back());
        spare.pop_back();
      }
    }
    if (acc == nullptr) acc = std::make_unique<Acc>(make());
    body(g, *acc);
    const std::lock_guard<std::mutex> lock(mutex);
    finished[g] = std::move(acc);
    for (; merged < groups && finished[merged] != nullptr; ++merged) {
      if (merged == 0) {
        total = std::move(finished[0]);
        continue;
      }
      total->Merge(*finished[merged]);
      finished[merged]->Reset();
      spare.push_back(std::move(finished[merged]));
    }
  }
  NB_DEMAND(merged == groups);
  return std::move(*total);
}

}  // namespace nicobench::esn
