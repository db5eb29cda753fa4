# nicobench::bench - the CLI, the pipeline, reports and figures, micro-benchmarks.
add_subdirectory(report)
add_subdirectory(pipeline)
add_subdirectory(study)
add_subdirectory(cli)
add_subdirectory(micro)
