# stages/sweep/: `orpose sweep CONFIG` — cross-validation folds x parameter
# grids run through orpose's own commands, resumable per (cell, fold) unit,
# summarised as one mean ± std table (Table 5.1 style).
orpose_library(orpose_stage_sweep
  SOURCES sweep_config.cc placeholders.cc sweep_plan.cc sweep_metrics.cc sweep_state.cc step_process.cc
          sweep_runner.cc sweep_summary.cc sweep_pivot.cc sweep_command.cc
  DEPS orpose_pipeline orpose_stage_eval)
