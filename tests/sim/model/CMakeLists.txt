nicobench_add_test(sim_model_test
  SOURCES robot_model_test.cc kinematics_test.cc
  LIBS nicobench::sim)
