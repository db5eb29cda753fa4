# Fuzz targets (tests/fuzz/<name>_fuzz.cc), each built twice:
#  - fuzz_<name>_replay, by every preset: replay_main.cc runs the committed corpus
#    tests/fuzz/corpus/<name>/ through the target as the ctest fuzz.<name>;
#  - fuzz_<name>, only with NICOBENCH_FUZZ (clang, scripts/fuzz): the libFuzzer binary. It
#    compiles just the sources under test plus core/common, so that a fuzz build does not
#    rebuild the whole project with clang on a shared machine.
set(NICOBENCH_FUZZ_TARGETS dataset_reader config_reader esn_grid_reader results_reader urdf_loader)
set(NICOBENCH_FUZZ_LIBS_dataset_reader nicobench::datasets)
set(NICOBENCH_FUZZ_LIBS_config_reader nicobench::pipeline)
set(NICOBENCH_FUZZ_LIBS_esn_grid_reader nicobench::pipeline)
set(NICOBENCH_FUZZ_LIBS_results_reader nicobench::report)
set(NICOBENCH_FUZZ_LIBS_urdf_loader nicobench::sim)

foreach(name IN LISTS NICOBENCH_FUZZ_TARGETS)
  add_executable(fuzz_${name}_replay ${name}_fuzz.cc replay_main.cc)
  nicobench_target_defaults(fuzz_${name}_replay)
  target_link_libraries(fuzz_${name}_replay PRIVATE ${NICOBENCH_FUZZ_LIBS_${name}})
  add_test(NAME fuzz.${name}
           COMMAND fuzz_${name}_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  nicobench_test_timeout(timeout 120)
  set_tests_properties(fuzz.${name} PROPERTIES TIMEOUT ${timeout} LABELS fuzz)
endforeach()

if(NOT NICOBENCH_FUZZ)
  return()
endif()

set(src ${PROJECT_SOURCE_DIR})
add_library(nicobench_fuzz_common STATIC
  ${src}/core/common/build_info.cc
  ${src}/core/common/check.cc
  ${src}/core/common/input_file.cc
  ${src}/core/common/interrupt_cleanup.cc
  ${src}/core/common/memory_estimate.cc
  ${src}/core/common/output_file.cc
  ${src}/core/common/parallelism.cc
  ${src}/core/common/progress.cc
  ${src}/core/common/random.cc
  ${src}/core/common/utf8_text.cc)
nicobench_target_defaults(nicobench_fuzz_common)
target_compile_definitions(nicobench_fuzz_common PRIVATE NICOBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(nicobench_fuzz_common nicobench_git_info)
target_include_directories(nicobench_fuzz_common PRIVATE ${NICOBENCH_GENERATED_DIR})
target_link_libraries(nicobench_fuzz_common PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX
                      nlohmann_json::nlohmann_json)
target_include_directories(nicobench_fuzz_common PRIVATE ${NICOBENCH_GENERATED_DIR})
add_dependencies(nicobench_fuzz_common nicobench_git_info)

set(NICOBENCH_FUZZ_SOURCES_dataset_reader
  ${src}/datasets/dataset_io.cc ${src}/datasets/hdf5_file.cc ${src}/datasets/labels.cc
  ${src}/datasets/schema.cc)
set(NICOBENCH_FUZZ_SOURCES_config_reader
  ${src}/bench/pipeline/config_reader.cc ${src}/bench/pipeline/feature_selection_mode.cc
  ${src}/bench/pipeline/reproduce_config.cc ${src}/core/esn/context.cc
  ${src}/sim/generator/simulator_options.cc ${src}/bench/report/json_text.cc)
set(NICOBENCH_FUZZ_SOURCES_esn_grid_reader
  ${src}/bench/pipeline/esn_grid.cc ${src}/core/esn/context.cc ${src}/core/esn/esn_inputs.cc
  ${src}/core/esn/reservoir_config.cc ${src}/bench/report/json_text.cc)
set(NICOBENCH_FUZZ_SOURCES_results_reader
  ${src}/bench/report/compare.cc ${src}/bench/report/json_path.cc
  ${src}/bench/report/results_document.cc ${src}/bench/report/json_text.cc)
set(NICOBENCH_FUZZ_SOURCES_urdf_loader ${src}/sim/model/robot_model.cc)

foreach(name IN LISTS NICOBENCH_FUZZ_TARGETS)
  add_executable(fuzz_${name} ${name}_fuzz.cc ${NICOBENCH_FUZZ_SOURCES_${name}})
  nicobench_target_defaults(fuzz_${name})
  target_link_libraries(fuzz_${name} PRIVATE nicobench_fuzz_common)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
# reproduce_config.cc sees the dataset types through feature_stage.h (declarations only).
target_include_directories(fuzz_config_reader PRIVATE ${HDF5_INCLUDE_DIRS})
target_include_directories(fuzz_dataset_reader PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(fuzz_dataset_reader PRIVATE ${HDF5_DEFINITIONS})
target_link_libraries(fuzz_dataset_reader PRIVATE ${HDF5_C_LIBRARIES})
# robot_model.cc resolves the bundled URDF against the source tree, as in the main build.
target_compile_definitions(fuzz_urdf_loader PRIVATE NICOBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(fuzz_urdf_loader SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
if(TARGET urdfdom::urdfdom_model)
  target_link_libraries(fuzz_urdf_loader PRIVATE urdfdom::urdfdom_model)
else()
  target_link_libraries(fuzz_urdf_loader PRIVATE ${urdfdom_LIBRARIES})
endif()
