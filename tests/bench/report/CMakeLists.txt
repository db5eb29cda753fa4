nicobench_add_test(bench_report_test
  SOURCES
    compare_test.cc
    figures_charts_test.cc
    figures_dendrogram_test.cc
    figures_som_test.cc
    figures_timeline_test.cc
    json_path_test.cc
    palette_test.cc
    paper_values_test.cc
    report_markdown_test.cc
    results_document_test.cc
    results_schema_test.cc
  LIBS nicobench::report)
