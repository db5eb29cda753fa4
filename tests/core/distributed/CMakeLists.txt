nicobench_add_test(core_distributed_test
  SOURCES communicator_test.cc
  LIBS nicobench::distributed)
# The same tests on 2 and 3 ranks (each rank runs every test; collectives in test order).
foreach(ranks 2 3)
  nicobench_add_mpi_test(mpi.communicator.n${ranks} RANKS ${ranks} TIMEOUT 120
                         COMMAND $<TARGET_FILE:core_distributed_test>)
endforeach()
