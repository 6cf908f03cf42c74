# stages/experiments/: thesis experiments that are not one stage's own
# (`orpose experiment fig-5-1`, fig_5_1.h); registered as subcommands of
# `orpose experiment` (stages/temporal/experiment_command.h).
orpose_library(orpose_experiments
  SOURCES fig_5_1.cc fig_5_1_command.cc
  DEPS orpose_pipeline orpose_datasets orpose_stage_train orpose_stage_eval orpose_stage_depth_decode)
