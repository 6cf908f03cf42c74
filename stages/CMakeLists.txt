# stages/: one folder per stage, each its own library; orpose_stages links
# them all and registers them (register_stages.cc).
add_subdirectory(depth_decode)
add_subdirectory(features)
add_subdirectory(eval)
add_subdirectory(pose3dps)
add_subdirectory(part_scoring)

orpose_library(orpose_stages
  SOURCES register_stages.cc
  DEPS orpose_pipeline orpose_stage_depth_decode orpose_stage_features orpose_stage_eval
       orpose_stage_part_scoring orpose_stage_pose3dps)
# The temporal MRF of ch. 4 (stage `temporal`) and `orpose experiment temporal`;
# stages/temporal/CMakeLists.txt links both into orpose_stages.
add_subdirectory(temporal)
# `orpose sweep`: cross-validation sweeps from YAML (stages/sweep/).
add_subdirectory(sweep)
target_link_libraries(orpose_stages PUBLIC orpose_stage_sweep)
# Multi-view fusion (§6.2.4.1) and the multi-view energy refinement (§6.2.4.2).
add_subdirectory(fusion)
add_subdirectory(mv_refine)
target_link_libraries(orpose_stages PUBLIC orpose_stage_fusion orpose_stage_mv_refine)
# `orpose train parts`: learning 3DPS models (stages/train/).
add_subdirectory(train)
target_link_libraries(orpose_stages PUBLIC orpose_stage_train)
# The random-forest prior (§6.2.3): stage `rf_prior`, `orpose train prior`;
# stages/rf_prior/CMakeLists.txt links it into orpose_stages and orpose_stage_train.
add_subdirectory(rf_prior)
# `orpose experiment fig-5-1` (stages/experiments/): Fig. 5.1, psi2D vs
# psi3D^4 on rendered two-person frames.
add_subdirectory(experiments)
target_link_libraries(orpose_stages PUBLIC orpose_experiments)
# `orpose train calibration` (stages/mv_refine/train_calibration.h) is a
# subcommand of `orpose train`; its library is in stages/mv_refine/.
target_link_libraries(orpose_stage_train PUBLIC orpose_stage_mv_refine_train)
# `orpose experiment multiview` (stages/experiments/multiview.h): §6.3's
# Table 6.2 and Fig. 6.6 by cross-validation.
target_link_libraries(orpose_stages PUBLIC orpose_experiments_multiview)
