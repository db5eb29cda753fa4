# nicobench::sim - the NICO robot in ODE (model, world, IK, hand synergies), actions,
# logger, generator; sim/render is EGL (its own target).
add_library(nicobench_sim STATIC
  model/kinematics.cc
  model/robot_model.cc
  world/objects.cc
  world/scenario.cc
  world/joint_servo.cc
  world/gravity_compensation.cc
  world/grasp_assist.cc
  world/fault_detector.cc
  world/world.cc
  world/grasp.cc
  world/hand_clearance.cc
  world/grasp_spin.cc
  control/hand_synergy.cc
  control/pinch_posture.cc
  control/reach_variability.cc
  control/synergy_timing.cc
  control/ik.cc
  control/ik_solver.cc
  control/network_ik.cc
  control/ik_network_training.cc)
add_library(nicobench::sim ALIAS nicobench_sim)
nicobench_target_defaults(nicobench_sim)
if(TARGET urdfdom::urdfdom_model)
  set(NICOBENCH_URDFDOM_LIBS urdfdom::urdfdom_model)
else()
  set(NICOBENCH_URDFDOM_LIBS ${urdfdom_LIBRARIES})
endif()
target_include_directories(nicobench_sim SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
target_link_libraries(nicobench_sim PUBLIC nicobench::core Eigen3::Eigen PkgConfig::ODE
                      PRIVATE ${NICOBENCH_URDFDOM_LIBS})
target_compile_definitions(nicobench_sim PRIVATE NICOBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_subdirectory(render)
# Action state machines, frame logger, generator.
include(control/actions.cmake)
add_subdirectory(logger)
add_subdirectory(generator)
# The IK network's model file lives with the other HDF5 formats in datasets/, but it
# stores sim's network types, so it is compiled into nicobench_sim (which links
# nicobench::datasets), not the other way round.
target_sources(nicobench_sim PRIVATE ${PROJECT_SOURCE_DIR}/datasets/ik_model_file.cc
                                     control/ik_network_cache.cc)
