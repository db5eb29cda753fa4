# Google Benchmark binaries, one per hot kernel family; each also runs as a ctest smoke
# test (see nicobench_add_benchmark in cmake/NicobenchHelpers.cmake).
nicobench_add_benchmark(random_benchmark SOURCES random_benchmark.cc LIBS nicobench::core)
nicobench_add_benchmark(render_benchmark SOURCES render_benchmark.cc LIBS nicobench::render)
nicobench_add_benchmark(som_benchmark SOURCES som_benchmark.cc LIBS nicobench::core)
nicobench_add_benchmark(dataset_io_benchmark SOURCES dataset_io_benchmark.cc LIBS nicobench::datasets)
nicobench_add_benchmark(correlation_benchmark SOURCES correlation_benchmark.cc LIBS nicobench::core)
nicobench_add_benchmark(windowing_benchmark SOURCES windowing_benchmark.cc LIBS nicobench::core)
nicobench_add_benchmark(esn_benchmark SOURCES esn_benchmark.cc LIBS nicobench::core)
nicobench_add_benchmark(physics_benchmark SOURCES physics_benchmark.cc LIBS nicobench::sim)
nicobench_add_benchmark(ik_benchmark SOURCES ik_benchmark.cc LIBS nicobench::sim)
nicobench_add_benchmark(generator_benchmark SOURCES generator_benchmark.cc LIBS nicobench::sim)
