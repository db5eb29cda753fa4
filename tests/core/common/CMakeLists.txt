nicobench_add_test(core_common_test
  SOURCES
    check_test.cc
    input_file_test.cc
    interrupt_cleanup_test.cc
    isa_test.cc
    memory_estimate_test.cc
    output_file_test.cc
    parallelism_test.cc
    progress_test.cc
    random_test.cc
    run_directory_test.cc
    utf8_text_test.cc
  LIBS nicobench::core)
find_package(Git QUIET)
add_test(NAME core.common.git_info
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/git_info_test -DGIT=${GIT_EXECUTABLE}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/git_info_test.cmake)
nicobench_test_timeout(timeout 60)
set_tests_properties(core.common.git_info PROPERTIES TIMEOUT ${timeout})
