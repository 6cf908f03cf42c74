# stages/pose3dps/: 3D pictorial structures inference (MISSION.md stage 4, §5.2):
# the model and its file, the generalised distance transform, the psi_3D terms,
# the neighbourhood map of Alg. 5.1, the tree DP, multi-person detection, the
# score-map contract with part_scoring, the candidates JSON, the stage class.
orpose_library(orpose_stage_pose3dps
  SOURCES pairwise.cc model.cc model_io.cc distance_transform.cc state_space.cc
          neighbourhood_map.cc edge_messages.cc tree_dp.cc synthetic_model.cc detection.cc candidates_json.cc score_maps.cc infer_frame.cc pose3dps_stage.cc
  DEPS orpose_pipeline)

if(ORPOSE_BUILD_BENCHMARKS)
  add_executable(orpose_bench_pose3dps bench_pose3dps.cc)
  target_link_libraries(orpose_bench_pose3dps PRIVATE orpose_stage_pose3dps)
  target_compile_options(orpose_bench_pose3dps PRIVATE -Wall -Wextra -Wno-unused-parameter)
endif()
# The window-scan messages (window_messages.h): the fast exact psi3d path.
target_sources(orpose_stage_pose3dps PRIVATE window_messages.cc)
# Skeleton overlays drawn by the pose3dps stage (overlay.h).
target_sources(orpose_stage_pose3dps PRIVATE overlay.cc)
# No fused multiply-add contraction in the kernels (AVX-512 implies FMA):
# the vector and scalar paths must round alike to agree bit for bit.
set_source_files_properties(window_messages.cc PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
