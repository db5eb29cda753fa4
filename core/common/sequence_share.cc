#include "core/common/sequence_share.h"

#include <vector>

#include "core/common/check.h"

namespace nicobench {

void SequenceShare::SumCounts(std::span<std::int64_t> counts) const {
  constexpr std::int64_t kExact = std::int64_t{1} << 53;
  std::vector<double> sums(counts.size(), 0.0);
  InOrder(sums, [&](std::span<double> s) {
    for (std::size_t i = 0; i < counts.size(); ++i) {
      NB_DEMAND(counts[i] >= -kExact && counts[i] <= kExact);
      s[i] += static_cast<double>(counts[i]);
    }
  });
  for (std::size_t i = 0; i < counts.size(); ++i) {
    NB_DEMAND(sums[i] >= -static_cast<double>(kExact) && sums[i] <= static_cast<double>(kExact));
    counts[i] = static_cast<std::int64_t>(sums[i]);
  }
}

}  // namespace nicobench
