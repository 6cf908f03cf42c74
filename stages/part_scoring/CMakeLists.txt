# stages/part_scoring/: linear part templates over a feature pyramid -> score
# maps (MISSION.md stage 3). The model and the score-map contract live in
# stages/pose3dps (the consumer), so this library depends on it.
orpose_library(orpose_stage_part_scoring
  SOURCES feature_pyramid.cc feature_adapter.cc template_scorer.cc eval_mask.cc part_scoring_stage.cc
  DEPS orpose_pipeline orpose_stage_pose3dps orpose_stage_features)

if(ORPOSE_BUILD_BENCHMARKS)
  add_executable(orpose_bench_part_scoring bench_part_scoring.cc)
  target_link_libraries(orpose_bench_part_scoring PRIVATE orpose_stage_part_scoring)
  target_compile_options(orpose_bench_part_scoring PRIVATE -Wall -Wextra -Wno-unused-parameter)
endif()

# FFT scorer (fft_scorer.h): FFTW3 single precision (Debian libfftw3-dev).
pkg_check_modules(FFTW3F REQUIRED IMPORTED_TARGET fftw3f)
target_sources(orpose_stage_part_scoring PRIVATE fft_scorer.cc bin_product.cc)
target_link_libraries(orpose_stage_part_scoring PRIVATE PkgConfig::FFTW3F)
