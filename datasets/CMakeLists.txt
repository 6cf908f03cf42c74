# datasets/: the synthetic OR generator (`orpose synth`), its presets in
# configs/synth/, and its benchmark.
set(ORPOSE_DATASETS_SOURCES
  scene.cc body_model.cc motion.cc renderer.cc sensor_model.cc ground_truth.cc
  synth_config.cc generator.cc preview.cc synth_command.cc)
# The sensor model's per-row passes vectorise only when the compiler may
# evaluate float operations unconditionally and sqrt needs no errno: neither
# flag changes a value (no reassociation, no reciprocals, IEEE rounding kept).
set_source_files_properties(sensor_model.cc PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
orpose_library(orpose_datasets
  SOURCES ${ORPOSE_DATASETS_SOURCES}
  DEPS orpose_io orpose_pipeline ${OpenCV_LIBS} Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads)

if(ORPOSE_BUILD_BENCHMARKS)
  add_executable(synth_benchmark synth_benchmark.cc)
  target_link_libraries(synth_benchmark PRIVATE orpose_datasets)
endif()

# Staged frames: chosen people at chosen poses in a planned room (staging.h),
# for controlled experiments (`orpose experiment fig-5-1`).
target_sources(orpose_datasets PRIVATE staging.cc)
