# stages/experiments/: thesis experiments that are not one stage's own
# (`orpose experiment fig-5-1`, fig_5_1.h); registered as subcommands of
# `orpose experiment` (stages/temporal/experiment_command.h).
orpose_library(orpose_experiments
  SOURCES fig_5_1.cc fig_5_1_command.cc
  DEPS orpose_pipeline orpose_datasets orpose_stage_train orpose_stage_eval orpose_stage_depth_decode)

# `orpose experiment multiview` (multiview.h): thesis §6.3, Table 6.2 and
# Fig. 6.6 by cross-validation, composed from the trainers and stages.
orpose_library(orpose_experiments_multiview
  SOURCES multiview.cc multiview_command.cc
  DEPS orpose_pipeline orpose_stage_eval orpose_stage_fusion orpose_stage_rf_prior orpose_stage_mv_refine
       orpose_stage_mv_refine_train)
