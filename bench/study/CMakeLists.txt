# nicobench::study - the stages over seeds and ablations, intervals and paired claims.
add_library(nicobench_study STATIC
  ablation.cc
  study.cc
  study_analysis.cc
  study_report.cc
  study_unit.cc)
add_library(nicobench::study ALIAS nicobench_study)
nicobench_target_defaults(nicobench_study)
target_link_libraries(nicobench_study PUBLIC nicobench::pipeline nicobench::stats)
