# core/esn: sources are listed here with target_sources(nicobench_core PRIVATE ...).
