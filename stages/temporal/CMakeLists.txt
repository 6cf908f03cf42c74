# stages/temporal/: thesis chapter 4 (§4.2): the solver of the temporal MRF
# (§4.2.3, eq. 4.1-4.6: TRW-S (Kolmogorov 2006) with a lower bound and gap,
# an exact tree DP, the sequence-MRF builder), the blobs and the tracker
# (§4.2.1-4.2.3.4), and the stage `temporal`.
orpose_library(orpose_stage_temporal
  SOURCES mrf_problem.cc tree_dp.cc trws.cc displacement.cc sequence_mrf.cc synthetic_sequence.cc icm.cc
          blobs.cc sequence_tracker.cc sequence_truth.cc temporal_stage.cc
  DEPS orpose_pipeline orpose_stage_fusion)
# The stage `temporal` (§4.2, temporal_stage.h) ships in the registry; its
# candidates reader and skeletons writer are fusion's.
target_link_libraries(orpose_stages PUBLIC orpose_stage_temporal)

if(ORPOSE_BUILD_BENCHMARKS)
  # A table of ms/iteration, iterations, bound and gap: TRW-S vs loopy BP and ICM.
  add_executable(orpose_bench_trws bench_trws.cc)
  target_link_libraries(orpose_bench_trws PRIVATE orpose_stage_temporal)
  target_compile_options(orpose_bench_trws PRIVATE -Wall -Wextra -Wno-unused-parameter)
  # Seconds per 100 frames x persons of the whole tracker, and its growth with
  # the sequence length; TRW-S against loopy BP in the same run.
  add_executable(orpose_bench_temporal bench_temporal.cc)
  target_link_libraries(orpose_bench_temporal PRIVATE orpose_stage_temporal)
  target_compile_options(orpose_bench_temporal PRIVATE -Wall -Wextra -Wno-unused-parameter)
endif()

# `orpose experiment temporal` (temporal_experiments.h): the chapter-4
# experiments (Table 4.1, Fig. 4.4-4.6, Table 4.2) with the ground truth, the
# BPD stand-in (oracle_detector.h) and the thesis's error measures.
orpose_library(orpose_temporal_experiments
  SOURCES oracle_detector.cc track_metrics.cc temporal_experiment_config.cc
          temporal_experiments.cc experiment_command.cc
  DEPS orpose_stage_temporal orpose_stage_eval orpose_stage_fusion)
target_link_libraries(orpose_stages PUBLIC orpose_temporal_experiments)
