# Tests of core/som (nicobench_add_test).
