# nicobench::sim - the NICO robot in ODE, actions, logger, generator; sim/render is EGL.
add_subdirectory(render)
