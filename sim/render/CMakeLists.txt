# sim/render: headless EGL + OpenGL snapshots (nicobench::render).
add_library(nicobench_render STATIC
  camera.cc
  contact_sheet.cc
  egl_context.cc
  frame_state.cc
  offscreen_renderer.cc
  png_writer.cc
  robot_scene.cc
  scene.cc
  trial_snapshots.cc)
add_library(nicobench::render ALIAS nicobench_render)
nicobench_target_defaults(nicobench_render)
target_link_libraries(nicobench_render
  PUBLIC nicobench::core nicobench::datasets nicobench::sim Eigen3::Eigen
  PRIVATE OpenGL::OpenGL OpenGL::EGL PkgConfig::CAIRO)
