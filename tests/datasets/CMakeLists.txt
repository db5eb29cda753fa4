# Tests of datasets/ (nicobench_add_test).
