# stages/mv_refine/: multi-view RGB-D energy refinement (MISSION.md stage 7,
# §6.2.4.2, eq. 6.2-6.5): Platt scaling, part lengths, confidence maps, the
# energy with analytic gradients, the exact tree DP, coarse-to-fine
# refinement, the Ceres polish, the stage class, a benchmark.
find_package(Ceres REQUIRED)
orpose_library(orpose_stage_mv_refine
  SOURCES format_json.cc platt.cc part_lengths.cc confidence.cc energy.cc tree_dp.cc refine.cc polish.cc mv_refine_stage.cc
  DEPS orpose_pipeline orpose_stage_fusion orpose_stage_pose3dps Ceres::ceres)

# The rendered scene of the tests and the benchmark (generator + synthetic score maps).
orpose_library(orpose_stage_mv_refine_synth
  SOURCES synthetic_scene.cc
  DEPS orpose_stage_mv_refine orpose_stage_depth_decode orpose_datasets)

if(ORPOSE_BUILD_BENCHMARKS)
  # ms per multi-view frame: fusion, each refinement round, polish; baselines in the same run.
  add_executable(orpose_bench_mv_refine bench_mv_refine.cc)
  target_link_libraries(orpose_bench_mv_refine PRIVATE orpose_stage_mv_refine_synth)
  target_compile_options(orpose_bench_mv_refine PRIVATE -Wall -Wextra -Wno-unused-parameter)
endif()

# `orpose train calibration`: Platt parameters of the part scores and the mean
# part lengths from annotated recordings (train_calibration.h); linked into
# `orpose train` by stages/CMakeLists.txt.
orpose_library(orpose_stage_mv_refine_train
  SOURCES train_calibration.cc train_calibration_command.cc
  DEPS orpose_pipeline orpose_stage_mv_refine orpose_stage_fusion)
