# sim/render: headless EGL + OpenGL snapshots (nicobench::render).
