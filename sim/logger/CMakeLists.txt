# The 60 Hz frame logger (World state -> 108 columns).
target_sources(nicobench_sim PRIVATE frame_logger.cc)
