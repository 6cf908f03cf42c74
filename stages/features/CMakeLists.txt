# stages/features/: the feature pyramid (MISSION.md stage 2): FMP HOG on
# colour and depth, HONV, HDD, concatenated per cell; the `features` stage
# caches it, part scoring can call the library directly (feature_set.h).
orpose_library(orpose_stage_features
  SOURCES resample.cc pyramid.cc hog.cc hog_reference.cc hdd.cc honv.cc feature_options.cc feature_set.cc feature_io.cc
          features_stage.cc worker_pool.cc hdd_reference.cc hog_pre4.cc pyramid_reference.cc
  DEPS orpose_pipeline)
# sqrt without errno (we never read it) lets the per-pixel loops vectorise;
# no fused multiply-add keeps every ISA's results identical (hot_loop.h).
target_compile_options(orpose_stage_features PRIVATE -fno-math-errno -ffp-contract=off)

if(ORPOSE_BUILD_BENCHMARKS)
  add_executable(orpose_bench_features features_benchmark.cc)
  target_link_libraries(orpose_bench_features PRIVATE orpose_stage_features orpose_stage_depth_decode)
  target_compile_options(orpose_bench_features PRIVATE -Wall -Wextra -Wno-unused-parameter)
  target_compile_definitions(orpose_bench_features PRIVATE ORPOSE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
