nicobench_add_test(bench_cli_test
  SOURCES cli/cli_test.cc
  LIBS nicobench::core)
target_compile_definitions(bench_cli_test PRIVATE NICOBENCH_BINARY="$<TARGET_FILE:nicobench>")
add_dependencies(bench_cli_test nicobench)
nicobench_add_test(bench_compare_command_test
  SOURCES cli/compare_command_test.cc
  LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(bench_compare_command_test PRIVATE NICOBENCH_BINARY="$<TARGET_FILE:nicobench>")
add_dependencies(bench_compare_command_test nicobench)

nicobench_add_test(bench_pipeline_test
  SOURCES
    pipeline/distributed_features_test.cc
    pipeline/feature_stage_test.cc
    pipeline/latest_link_test.cc
    pipeline/reproduce_config_test.cc
    pipeline/som_stage_test.cc
  LIBS nicobench::pipeline)
add_subdirectory(report)
add_subdirectory(study)

nicobench_add_test(bench_features_command_test
  SOURCES cli/features_command_test.cc
  LIBS nicobench::datasets nlohmann_json::nlohmann_json)
target_compile_definitions(bench_features_command_test PRIVATE NICOBENCH_BINARY="$<TARGET_FILE:nicobench>")
add_dependencies(bench_features_command_test nicobench)
# ESN grid config and stage
nicobench_add_test(bench_pipeline_esn_test
  SOURCES pipeline/esn_grid_test.cc pipeline/esn_stage_test.cc
  LIBS nicobench::pipeline)
# The ESN grid's plan and its runs over teams of ranks: one process here, 2 and 3 ranks
# under mpirun.
nicobench_add_test(bench_pipeline_esn_grid_test
  SOURCES pipeline/distributed_esn_grid_test.cc pipeline/esn_team_plan_test.cc
  LIBS nicobench::pipeline)
foreach(ranks 2 3)
  nicobench_add_mpi_test(mpi.esn_grid.n${ranks} RANKS ${ranks} TIMEOUT 120
                         COMMAND $<TARGET_FILE:bench_pipeline_esn_grid_test>)
endforeach()

nicobench_add_test(bench_codebook_command_test
  SOURCES cli/codebook_command_test.cc
  LIBS nicobench::datasets nlohmann_json::nlohmann_json)
target_compile_definitions(bench_codebook_command_test PRIVATE NICOBENCH_BINARY="$<TARGET_FILE:nicobench>")
add_dependencies(bench_codebook_command_test nicobench)

nicobench_add_test(bench_cli_esn_test
  SOURCES cli/esn_command_test.cc
  LIBS nicobench::datasets nlohmann_json::nlohmann_json)
target_compile_definitions(bench_cli_esn_test PRIVATE NICOBENCH_BINARY="$<TARGET_FILE:nicobench>")
add_dependencies(bench_cli_esn_test nicobench)
# nicobench bench: per-stage throughput
nicobench_add_test(bench_stage_bench_test
  SOURCES pipeline/stage_bench_test.cc pipeline/machine_peaks_test.cc
          pipeline/memory_high_water_test.cc pipeline/bench_slice_test.cc
  LIBS nicobench::pipeline)
nicobench_add_test(bench_cli_bench_test
  SOURCES cli/bench_command_test.cc
  LIBS nicobench::datasets nlohmann_json::nlohmann_json)
target_compile_definitions(bench_cli_bench_test PRIVATE NICOBENCH_BINARY="$<TARGET_FILE:nicobench>")
add_dependencies(bench_cli_bench_test nicobench)

# The small configuration end to end, compared with the committed accuracy baseline.
add_test(NAME e2e.reproduce_small
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/bench/reproduce_small_e2e.sh
                 $<TARGET_FILE:nicobench> ${PROJECT_BINARY_DIR}/e2e-small
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
nicobench_test_timeout(e2e_timeout 900)
set_tests_properties(e2e.reproduce_small PROPERTIES TIMEOUT ${e2e_timeout} LABELS e2e RUN_SERIAL TRUE
                     FIXTURES_SETUP small_run)
# Checks on that run's results.json and report.md; they run after it.
add_executable(bench_reproduce_small_results_test reproduce_small_results_test.cc)
nicobench_target_defaults(bench_reproduce_small_results_test)
target_link_libraries(bench_reproduce_small_results_test PRIVATE nicobench::pipeline
                      GTest::gtest GTest::gtest_main)
target_compile_definitions(bench_reproduce_small_results_test PRIVATE
                           NICOBENCH_SMALL_RUN_DIR="${PROJECT_BINARY_DIR}/e2e-small")
add_test(NAME e2e.reproduce_small_results COMMAND bench_reproduce_small_results_test
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(e2e.reproduce_small_results PROPERTIES LABELS e2e FIXTURES_REQUIRED small_run)

nicobench_add_test(bench_cli_interrupt_test
  SOURCES cli/interrupt_test.cc
  LIBS nicobench::core)
target_compile_definitions(bench_cli_interrupt_test PRIVATE NICOBENCH_BINARY="$<TARGET_FILE:nicobench>")
add_dependencies(bench_cli_interrupt_test nicobench)
nicobench_add_test(bench_cli_edge_values_test
  SOURCES cli/edge_values_test.cc
  LIBS nicobench::core)
target_compile_definitions(bench_cli_edge_values_test PRIVATE NICOBENCH_BINARY="$<TARGET_FILE:nicobench>")
add_dependencies(bench_cli_edge_values_test nicobench)

# nicobench study: the small study end to end, with two resumes.
add_test(NAME e2e.study_small
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/bench/study_small_e2e.sh
                 $<TARGET_FILE:nicobench> ${PROJECT_BINARY_DIR}/e2e-study-small
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(e2e.study_small PROPERTIES TIMEOUT ${e2e_timeout} LABELS e2e RUN_SERIAL TRUE)
nicobench_add_test(bench_cli_field_options_test
  SOURCES cli/field_options_test.cc ${PROJECT_SOURCE_DIR}/bench/cli/field_options.cc
  LIBS nicobench::core)

# The stages under mpirun on 2 and 3 ranks against one process.
nicobench_add_mpi_test(mpi.generate SCRIPT TIMEOUT 300
  COMMAND bash ${PROJECT_SOURCE_DIR}/tests/bench/mpi_generate_e2e.sh
          $<TARGET_FILE:nicobench> ${PROJECT_BINARY_DIR}/mpi-generate)
# On the small preset's dataset, after e2e.reproduce_small wrote it.
nicobench_add_mpi_test(mpi.features SCRIPT TIMEOUT 300
  COMMAND bash ${PROJECT_SOURCE_DIR}/tests/bench/mpi_features_e2e.sh
          $<TARGET_FILE:nicobench> ${PROJECT_BINARY_DIR}/e2e-small/dataset.h5
          ${PROJECT_BINARY_DIR}/mpi-features)
set_tests_properties(mpi.features PROPERTIES FIXTURES_REQUIRED small_run)
nicobench_add_mpi_test(mpi.som_esn SCRIPT TIMEOUT 300
  COMMAND bash ${PROJECT_SOURCE_DIR}/tests/bench/mpi_som_esn_e2e.sh
          $<TARGET_FILE:nicobench> ${PROJECT_BINARY_DIR}/e2e-small ${PROJECT_BINARY_DIR}/mpi-som-esn)
set_tests_properties(mpi.som_esn PROPERTIES FIXTURES_REQUIRED small_run)
nicobench_add_mpi_test(mpi.reproduce SCRIPT TIMEOUT 600
  COMMAND bash ${PROJECT_SOURCE_DIR}/tests/bench/mpi_reproduce_e2e.sh
          $<TARGET_FILE:nicobench> ${PROJECT_BINARY_DIR}/e2e-small ${PROJECT_BINARY_DIR}/mpi-reproduce)
set_tests_properties(mpi.reproduce PROPERTIES FIXTURES_REQUIRED small_run)
# The study's units over 2 ranks; after e2e.study_small, which caches the small preset's
# datasets of seeds 0 and 1 (when both run).
nicobench_add_mpi_test(mpi.study SCRIPT TIMEOUT 600
  COMMAND bash ${PROJECT_SOURCE_DIR}/tests/bench/mpi_study_e2e.sh
          $<TARGET_FILE:nicobench> ${PROJECT_BINARY_DIR}/mpi-study)
set_tests_properties(mpi.study PROPERTIES DEPENDS e2e.study_small)
