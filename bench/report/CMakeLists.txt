# nicobench::report - figures (Cairo PNG), results.json helpers, report.md, regression compare.
add_library(nicobench_report STATIC
  canvas.cc
  compare.cc
  figures_charts.cc
  figures_dendrogram.cc
  figures_som.cc
  figures_timeline.cc
  json_path.cc
  json_text.cc
  palette.cc
  paper_values.cc
  plot.cc
  report_markdown.cc
  results_document.cc)
add_library(nicobench::report ALIAS nicobench_report)
nicobench_target_defaults(nicobench_report)
target_link_libraries(nicobench_report PUBLIC nicobench::core PkgConfig::CAIRO nlohmann_json::nlohmann_json)
