# nicobench::distributed - the ranks of a data-parallel run (MPI when NICOBENCH_MPI is on,
# a single rank otherwise). Apart from nicobench::core so that core stays Eigen + OpenMP.
add_library(nicobench_distributed STATIC communicator.cc)
add_library(nicobench::distributed ALIAS nicobench_distributed)
nicobench_target_defaults(nicobench_distributed)
target_link_libraries(nicobench_distributed PUBLIC nicobench::core)
if(NICOBENCH_HAVE_MPI)
  target_link_libraries(nicobench_distributed PRIVATE MPI::MPI_C)
  target_compile_definitions(nicobench_distributed PRIVATE NICOBENCH_HAVE_MPI)
endif()
