#include "core/som/grid_search.h"

#include <gtest/gtest.h>

#include <vector>

#include "core/common/check.h"
#include "tests/core/som/som_test_data.h"

namespace nicobench::som {
namespace {

TEST(GridSearchTest, TrainsEverySizeAndTabulates) {
  // Labels = the blob a sample came from; bigger maps resolve blobs at least as well.
  const int n = 1200;
  const MatrixXf x = testing::GaussianBlobs(n, 3, 4, 1);
  std::vector<int> phase(n), action(n), grasp(n, 0);
  for (int i = 0; i < n; ++i) {
    phase[i] = x(0, i) > 0 ? 1 : 0;
    action[i] = x(1, i) > 0 ? 1 : 0;
  }
  const metrics::SampleLabels labels{phase, action, grasp};
  const SomConfig base = DefaultSomConfig(1, 1);
  const std::vector<GridSearchRow> rows =
      RunGridSearch(x, labels, {{2, 2}, {6, 6}}, base, Parallelism(2));
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1].rows, 6);
  EXPECT_EQ(rows[1].cols, 6);
  for (const GridSearchRow& row : rows) {
    EXPECT_GT(row.active, 0.0);
    EXPECT_LE(row.active, 1.0);
    EXPECT_DOUBLE_EQ(row.grasp_purity, 1.0);  // a single grasp label
  }
  EXPECT_GE(rows[1].phase_purity, rows[0].phase_purity);
  EXPECT_LT(rows[1].quantization_error, rows[0].quantization_error);
  const std::string table = GridSearchTable(rows);
  EXPECT_NE(table.find("| 6x6 |"), std::string::npos) << table;
  EXPECT_NE(table.find("+0.0 |"), std::string::npos) << table;
  EXPECT_THROW(RunGridSearch(x, labels, {}, base, Parallelism(1)), InputError);
  EXPECT_THROW(RunGridSearch(x, labels, {{0, 3}}, base, Parallelism(1)), InputError);
}

}  // namespace
}  // namespace nicobench::som
