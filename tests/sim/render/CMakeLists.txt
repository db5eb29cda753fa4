# Tests of sim/render (EGL tests skip, visibly, where no EGL display exists).
nicobench_add_test(sim_render_test
  SOURCES
    camera_test.cc
    contact_sheet_test.cc
    egl_context_test.cc
    frame_state_test.cc
    offscreen_renderer_test.cc
    png_writer_test.cc
    robot_scene_test.cc
    scene_test.cc
    trial_snapshots_test.cc
  LIBS nicobench::render)

# Runs the nicobench binary's snapshot subcommand.
nicobench_add_test(sim_render_snapshot_cli_test
  SOURCES snapshot_cli_test.cc
  LIBS nicobench::render nlohmann_json::nlohmann_json)
target_compile_definitions(sim_render_snapshot_cli_test PRIVATE NICOBENCH_BINARY="$<TARGET_FILE:nicobench>")
add_dependencies(sim_render_snapshot_cli_test nicobench)
