#include "bench/report/report_markdown.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "bench/report/results_document.h"
#include "tests/bench/report/figure_test_util.h"

namespace nicobench::report {
namespace {

nlohmann::json Fixture() { return ReadJsonFile("tests/testdata/results_full.json"); }

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(ReportMarkdownTest, FullResultsGivePaperOursDifference) {
  const std::string md = RenderReportMarkdown(Fixture(), "/nonexistent/figures", "figures");
  // Table 1: A-SOM phase purity 73.9 % in the paper, 74.5 % here.
  EXPECT_TRUE(Contains(md, "| A-SOM | phase purity | 73.9 % | 74.5 % | +0.6 pp |")) << md;
  EXPECT_TRUE(Contains(md, "| H-SOM | grasp purity | 97.2 % | 97.5 % | +0.3 pp |")) << md;
  EXPECT_TRUE(Contains(md, "| H-SOM | grid | 18 x 18 | 18 x 18 | |")) << md;
  // Table 2 with the gains over ctx-no.
  EXPECT_TRUE(Contains(md, "| ctx-no | 22D | 93.9 % | 94.1 % | +0.2 pp | - | - |")) << md;
  EXPECT_TRUE(Contains(md, "| ctx-all | 31D | 94.9 % | 95.0 % | +0.1 pp | +1.0 pp | +0.9 pp |"))
      << md;
  // Table 3, R9.
  EXPECT_TRUE(Contains(md, "| R9 | 1000 | 0.90 | 0.10 | 1e-04 | 96.7 % / 96.8 % (+0.1 pp) |"))
      << md;
  // Dataset and single trial side by side.
  EXPECT_TRUE(Contains(md, "| frames | 1,284,794 | 1,279,310 | -5484 (-0.4 %) |")) << md;
  EXPECT_TRUE(Contains(md, "| unique A-SOM neurons visited | 46 | 44 | -2 (-4.3 %) |")) << md;
  EXPECT_TRUE(Contains(md, "| ctx-no accuracy | 98.4 % | 98.4 % | +0.0 pp |")) << md;
  // Prediction: R5 and R9 per horizon, the support decoder and both baselines beside the
  // model (a method the results lack is "-"); the imagination summary.
  EXPECT_TRUE(Contains(md, "**R9 ctx-all** (N = 1,000)")) << md;
  EXPECT_TRUE(Contains(md,
                       "| 1 | 61.0 % | 63.0 % | 50.0 % | 52.0 % | 70.0 % | 72.0 % | 65.0 % | "
                       "64.0 % | 85.0 % | 86.0 % | 80.0 % | 81.0 % | 0.5 |"))
      << md;
  EXPECT_TRUE(Contains(md, "| 2 | 51.0 % | 53.0 % | 40.0 % |")) << md;
  {
    nlohmann::json lacking = Fixture();
    nlohmann::json& horizons = lacking["prediction"]["runs"][0]["horizons"];
    for (auto it = horizons.begin(); it != horizons.end(); ++it) {
      if ((*it)["h"] == 2 && (*it)["method"] == "model_support") {
        horizons.erase(it);
        break;
      }
    }
    EXPECT_TRUE(Contains(RenderReportMarkdown(lacking, "/nonexistent/figures", "figures"),
                         "| 2 | 51.0 % | - | 40.0 % |"));
  }
  EXPECT_TRUE(
      Contains(md, "| R5 | ctx-no | 830 | 47.5 | 6.25 | 6.75 | 4.5 | 55.0 % | 58.0 % | 41.0 % |"))
      << md;
  // Throughput, scaling, stage times.
  EXPECT_TRUE(Contains(md, "| som_bmu | samples/s | 410,000 | 799,500 | 1.95x | 5 |")) << md;
  EXPECT_TRUE(Contains(md, "| esn | 120.5 s |")) << md;
  EXPECT_TRUE(Contains(md, "Retried trials by cause: joint_limit 1, nan 3.")) << md;
  EXPECT_FALSE(Contains(md, "not run")) << md;
  EXPECT_FALSE(Contains(md, "-0.0 pp")) << md;  // 94.55 % vs 94.6 % rounds to +0.0
  // Figures are absent on disk: named, not linked.
  EXPECT_TRUE(Contains(md, "not rendered (`figures/a_som_phase.png` missing)")) << md;
}

TEST(ReportMarkdownTest, StageMeasuredAtOneThreadHasNoSpeedup) {
  nlohmann::json results = Fixture();
  results["throughput"].push_back({{"stage", "snapshots"},
                                   {"threads", 1},
                                   {"unit", "frames/s"},
                                   {"value", 1449.2},
                                   {"repetitions", 3}});
  const std::string md = RenderReportMarkdown(results, "figures");
  EXPECT_TRUE(Contains(md, "| snapshots | frames/s | 1,449 | - | - | 3 |")) << md;
}

TEST(ReportMarkdownTest, ThroughputColumnsFollowTheMeasuredThreadList) {
  nlohmann::json results = Fixture();
  results["throughput"] = {{{"stage", "som"},
                            {"threads", 1},
                            {"unit", "samples/s"},
                            {"value", 10.0},
                            {"repetitions", 2}},
                           {{"stage", "som"},
                            {"threads", 4},
                            {"unit", "samples/s"},
                            {"value", 30.0},
                            {"repetitions", 2}},
                           {{"stage", "som"},
                            {"threads", 8},
                            {"unit", "samples/s"},
                            {"value", 50.0},
                            {"repetitions", 2}}};
  results["scaling"] = nlohmann::json::object();
  const std::string md = RenderReportMarkdown(results, "figures");
  EXPECT_TRUE(Contains(md, "| stage | unit | 1 thread | 4 threads | 8 threads | speed-up |")) << md;
  EXPECT_TRUE(Contains(md, "| som | samples/s | 10 | 30 | 50 | - | 2 |")) << md;
  EXPECT_FALSE(Contains(md, "| 2 threads |")) << md;
}

TEST(ReportMarkdownTest, EmptyResultsRenderNotRunEverywhere) {
  const std::string md = RenderReportMarkdown(nlohmann::json::object(), "figures");
  for (const char* section :
       {"dataset", "features", "som", "esn", "single_trial", "prediction", "throughput",
        "stage_seconds"}) {
    EXPECT_TRUE(Contains(md, std::string("no `") + section + "` section")) << section << "\n" << md;
  }
}

TEST(ReportMarkdownTest, MistypedValuesNeverCrash) {
  nlohmann::json results = Fixture();
  results["som"]["arm"] = "oops";
  results["esn"]["runs"] = {1, "two", nullptr, {{"run", 5}}};
  results["throughput"] = {{{"stage", 3}}, 7};
  results["stage_seconds"] = {{"som", "slow"}};
  results["single_trial"]["steps"] = nullptr;
  const std::string md = RenderReportMarkdown(results, "figures");
  EXPECT_TRUE(Contains(md, "| A-SOM | phase purity | 73.9 % | - | - |")) << md;
  EXPECT_TRUE(Contains(md, "| timesteps on the A-SOM | 68 | - | - |")) << md;
  EXPECT_NO_THROW(RenderReportMarkdown(nlohmann::json::array(), "figures"));
  EXPECT_NO_THROW(RenderReportMarkdown(nullptr, "figures"));
}

TEST(ReportMarkdownTest, ResultsFiguresAndLinks) {
  const auto dir = testing::FigureDir();
  const nlohmann::json results = Fixture();
  const auto written = RenderResultsFigures(results, dir / "figures");
  ASSERT_EQ(written.size(), 2u);
  for (const auto& png_path : written) {
    testing::Png png(png_path);
    EXPECT_TRUE(png.ok()) << png_path;
    EXPECT_EQ(png.Pixel(0, 0), 0xffffffu);
  }
  const auto report = WriteReportMarkdown(results, dir);
  const std::string md = testing::ReadBytes(report);
  EXPECT_TRUE(Contains(
      md,
      "![PRA per reservoir configuration and context, ours and the paper's](figures/esn_pra.png)"))
      << md;
  EXPECT_TRUE(Contains(md, "(figures/scaling.png)")) << md;
  EXPECT_TRUE(Contains(md, "`figures/dendrogram.png` missing")) << md;
  // No data, no figures.
  EXPECT_TRUE(RenderResultsFigures(nlohmann::json::object(), dir / "none").empty());
}

}  // namespace
}  // namespace nicobench::report
