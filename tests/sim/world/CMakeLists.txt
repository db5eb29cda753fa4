nicobench_add_test(sim_world_test
  SOURCES world_test.cc pick_test.cc joint_servo_test.cc world_parts_test.cc scenario_test.cc
    hand_clearance_test.cc grasp_spin_test.cc
  LIBS nicobench::sim)
