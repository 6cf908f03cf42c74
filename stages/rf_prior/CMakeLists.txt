# stages/rf_prior/: the random-forest prior of §6.2.3 (MISSION.md stage 5):
# features of a skeleton candidate in the room frame, auto-context layers of
# OpenCV random forests (cv::ml::RTrees), the model file, the stage
# `rf_prior` and `orpose train prior` (§6.3.2, Fig. 6.6a).
find_package(OpenCV REQUIRED COMPONENTS core ml)
orpose_library(orpose_stage_rf_prior
  SOURCES prior_features.cc prior_forest.cc prior_model.cc prior_candidates.cc rf_prior_stage.cc
          train_prior.cc train_prior_command.cc constructed_skeletons.cc
  DEPS orpose_pipeline orpose_stage_fusion orpose_stage_eval opencv_core opencv_ml)
target_link_libraries(orpose_stages PUBLIC orpose_stage_rf_prior)
# `orpose train prior` is a subcommand of `orpose train` (stages/train/train_command.cc).
target_link_libraries(orpose_stage_train PUBLIC orpose_stage_rf_prior)

if(ORPOSE_BUILD_BENCHMARKS)
  # ms per candidate and per multi-view frame of the prior, by layer.
  add_executable(orpose_bench_rf_prior bench_rf_prior.cc)
  target_link_libraries(orpose_bench_rf_prior PRIVATE orpose_stage_rf_prior)
  target_compile_options(orpose_bench_rf_prior PRIVATE -Wall -Wextra -Wno-unused-parameter)
endif()
