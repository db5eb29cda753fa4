# Shared settings for the project's own targets (never applied to dependencies).
function(nicobench_target_defaults target)
  set_property(GLOBAL APPEND PROPERTY NICOBENCH_TARGETS ${target})  # for precompiled headers
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror)
  # No implicit a * b + c -> fma contraction: GCC forms FMAs where inlining and the
  # optimisation level let it see the pair, so the same source gave different bits at the
  # release -O3 and the sanitizer preset's level (the datasets diverged within one trial).
  # Our kernels ask for their FMAs explicitly (intrinsics, Eigen's packet math).
  target_compile_options(${target} PRIVATE -ffp-contract=off)
  if(NICOBENCH_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12 reports false "may be used uninitialized" inside std::regex and std::function
    # once the sanitizers instrument them.
    target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized)
  endif()
  if(NICOBENCH_ARCH AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
    target_compile_options(${target} PRIVATE -march=${NICOBENCH_ARCH})
  endif()
  # One layer owns the cores: our OpenMP loops, not Eigen's internal threading.
  target_compile_definitions(${target} PRIVATE EIGEN_DONT_PARALLELIZE)
  target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR})
endfunction()

# nicobench_test_timeout(OUT seconds): a test's time limit for this build. The sanitizers'
# instrumented code (at the asan preset's -O1) ran the end-to-end tests 10-19x slower than
# the release build on this 2-core machine (e2e.reproduce_small 12 s against 129 s,
# e2e.study_small 9 s against 170 s), past the release limits' margins, so their limits
# are 4x as long there.
function(nicobench_test_timeout out seconds)
  if(NICOBENCH_SANITIZE)
    math(EXPR seconds "${seconds} * 4")
  endif()
  set(${out} ${seconds} PARENT_SCOPE)
endfunction()

# nicobench_add_test(NAME SOURCES a.cc b.cc LIBS x y [TIMEOUT s])
# One GoogleTest binary; every TEST becomes a ctest entry.
function(nicobench_add_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  nicobench_target_defaults(${name})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  # The simulator's recorded fingerprints (hashes of frames) hold for GCC on the default
  # architecture at any optimisation level, instrumented or not (-ffp-contract=off above);
  # another -march changes Eigen's packet width and so its sums' order, and another
  # compiler its code, so the tests that compare fingerprints skip them there.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND NICOBENCH_ARCH STREQUAL "x86-64-v3")
    target_compile_definitions(${name} PRIVATE NICOBENCH_FINGERPRINT_BUILD=1)
  else()
    target_compile_definitions(${name} PRIVATE NICOBENCH_FINGERPRINT_BUILD=0)
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  nicobench_test_timeout(ARG_TIMEOUT ${ARG_TIMEOUT})
  gtest_discover_tests(${name}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    PROPERTIES TIMEOUT ${ARG_TIMEOUT}
    DISCOVERY_TIMEOUT 60)
endfunction()

# nicobench_add_benchmark(NAME SOURCES a.cc LIBS x y)
# A Google Benchmark binary; it also runs as a ctest smoke test with a tiny min time.
function(nicobench_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  if(NOT NICOBENCH_BUILD_BENCHMARKS)
    return()
  endif()
  add_executable(${name} ${ARG_SOURCES})
  nicobench_target_defaults(${name})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark benchmark::benchmark_main)
  if(NICOBENCH_BUILD_TESTS)
    add_test(NAME smoke.${name}
             COMMAND ${name} --benchmark_min_time=0.001 --benchmark_repetitions=1
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    nicobench_test_timeout(timeout 300)
    set_tests_properties(smoke.${name} PROPERTIES TIMEOUT ${timeout} LABELS smoke)
  endif()
endfunction()

# nicobench_add_mpi_test(NAME RANKS n COMMAND cmd args... [TIMEOUT s])
# nicobench_add_mpi_test(NAME SCRIPT COMMAND cmd args... [TIMEOUT s])
# A ctest entry that runs COMMAND under `mpirun --oversubscribe -n RANKS` on this machine
# (loopback), or, with SCRIPT, a script that starts mpirun itself: the environment
# variable NICOBENCH_MPIRUN holds "mpirun --oversubscribe". OpenMPI refuses to start as root unless told twice, so the two
# OMPI_ALLOW_RUN_AS_ROOT variables are set (containers and CI often run as root).
# NICOBENCH_EXPECT_RANKS tells a test how many ranks it must see. Without MPI the entry
# reports itself skipped, with the reason.
function(nicobench_add_mpi_test name)
  cmake_parse_arguments(ARG "SCRIPT" "RANKS;TIMEOUT" "COMMAND;LABELS" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  nicobench_test_timeout(ARG_TIMEOUT ${ARG_TIMEOUT})
  if(NICOBENCH_HAVE_MPI)
    if(ARG_SCRIPT)
      add_test(NAME ${name} COMMAND ${ARG_COMMAND} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    else()
      add_test(NAME ${name}
               COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe ${MPIEXEC_NUMPROC_FLAG} ${ARG_RANKS}
                       ${MPIEXEC_PREFLAGS} ${ARG_COMMAND}
               WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    endif()
    # vader's single-copy path needs ptrace rights that containers often lack.
    set_tests_properties(${name} PROPERTIES ENVIRONMENT
      "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_btl_vader_single_copy_mechanism=none;NICOBENCH_EXPECT_RANKS=${ARG_RANKS};NICOBENCH_MPIRUN=${MPIEXEC_EXECUTABLE} --oversubscribe")
    if(NICOBENCH_SANITIZE)
      # OpenMPI's leaks past MPI_Finalize start in components it has unloaded: only a full
      # unwind reaches the libraries tests/sanitizers/lsan.supp names.
      set_property(TEST ${name} APPEND PROPERTY ENVIRONMENT
                   "ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:fast_unwind_on_malloc=0")
    endif()
  else()
    add_test(NAME ${name}
             COMMAND sh -c "echo 'skipped: nicobench was built without MPI (NICOBENCH_MPI; install libopenmpi-dev and openmpi-bin)'; exit 77")
    set_tests_properties(${name} PROPERTIES SKIP_RETURN_CODE 77)
  endif()
  set_tests_properties(${name} PROPERTIES TIMEOUT ${ARG_TIMEOUT} LABELS "mpi;${ARG_LABELS}")
endfunction()
