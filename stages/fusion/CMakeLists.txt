# stages/fusion/: multi-view fusion (MISSION.md stage 6, §6.2.4.1): the
# candidates reader, the merge / side-vote algorithm, the 3D skeletons file
# (shared with mv_refine), the stage class.
orpose_library(orpose_stage_fusion
  SOURCES fusion.cc candidates_reader.cc candidates_source.cc skeletons_json.cc fusion_stage.cc
  DEPS orpose_pipeline)
