# Tests of sim/render (EGL tests skip, visibly, where no EGL display exists).
nicobench_add_test(sim_render_test
  SOURCES
    camera_test.cc
    contact_sheet_test.cc
    egl_context_test.cc
    offscreen_renderer_test.cc
    png_writer_test.cc
    scene_test.cc
  LIBS nicobench::render)
