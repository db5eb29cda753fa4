# Tests of datasets/ (nicobench_add_test).
nicobench_add_test(datasets_test
  SOURCES
    dataset_io_test.cc
    hdf5_file_test.cc
    labels_test.cc
    schema_test.cc
  LIBS nicobench::datasets)
