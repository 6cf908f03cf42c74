# stages/train/: learning 3DPS models (§5.2.5 after Yang & Ramanan 2013):
# mixtures, the structured SVM's dual QP, hard-negative mining, the staged
# schedule, held-out evaluation; `orpose train parts`.
orpose_library(orpose_stage_train
  SOURCES weight_layout.cc dual_qp.cc train_options.cc training_data.cc mixtures.cc examples.cc mining.cc
          heldout.cc eval_only.cc trainer.cc train_command.cc
  DEPS orpose_pipeline orpose_stage_features orpose_stage_depth_decode orpose_stage_part_scoring
       orpose_stage_pose3dps orpose_stage_eval)

# orpose_bench_detect: features + scoring + psi3D^4 + NMS per view-frame on
# rendered ceiling frames, GEMM vs FFT scoring, full vs depth-guided pyramid.
if(ORPOSE_BUILD_BENCHMARKS)
  add_executable(orpose_bench_detect bench_detect.cc)
  target_link_libraries(orpose_bench_detect PRIVATE orpose_stage_train orpose_datasets)
  target_compile_options(orpose_bench_detect PRIVATE -Wall -Wextra -Wno-unused-parameter)
  target_compile_definitions(orpose_bench_detect PRIVATE ORPOSE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
