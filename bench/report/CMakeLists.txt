# nicobench::report - figures (Cairo PNG), results.json helpers, report.md, regression compare.
add_library(nicobench_report STATIC
  canvas.cc
  figures_charts.cc
  figures_dendrogram.cc
  figures_som.cc
  figures_timeline.cc
  palette.cc
  plot.cc)
add_library(nicobench::report ALIAS nicobench_report)
nicobench_target_defaults(nicobench_report)
target_link_libraries(nicobench_report PUBLIC nicobench::core PkgConfig::CAIRO nlohmann_json::nlohmann_json)
