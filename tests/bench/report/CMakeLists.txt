nicobench_add_test(bench_report_test
  SOURCES
    figures_charts_test.cc
    figures_dendrogram_test.cc
    figures_som_test.cc
    figures_timeline_test.cc
    palette_test.cc
  LIBS nicobench::report)
