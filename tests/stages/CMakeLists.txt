# Stage tests: one executable per file, tests/stages/<name>_test.cc -> stages_<name>_test.
file(GLOB ORPOSE_STAGE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
foreach(src ${ORPOSE_STAGE_TESTS})
  get_filename_component(stem ${src} NAME_WE)
  orpose_test(stages_${stem} SOURCES ${src} DEPS orpose_stages orpose_test_stages)
endforeach()
# pose3dps_* and part_scoring_* tests name their stage libraries (also in orpose_stages).
foreach(src ${ORPOSE_STAGE_TESTS})
  get_filename_component(stem ${src} NAME_WE)
  if(stem MATCHES "^(pose3dps|part_scoring)_")
    target_link_libraries(stages_${stem} PRIVATE orpose_stage_part_scoring orpose_stage_pose3dps)
  endif()
endforeach()
# stages/temporal/ is not in orpose_stages (it registers no stage yet): its tests link it directly.
foreach(src ${ORPOSE_STAGE_TESTS})
  get_filename_component(stem ${src} NAME_WE)
  if(stem MATCHES "^temporal_")
    target_link_libraries(stages_${stem} PRIVATE orpose_stage_temporal)
  endif()
endforeach()
# fusion_* and mv_refine_* tests: the refinement tests render people with the
# generator (stages/mv_refine/synthetic_scene.h).
foreach(src ${ORPOSE_STAGE_TESTS})
  get_filename_component(stem ${src} NAME_WE)
  if(stem MATCHES "^(fusion|mv_refine)_")
    target_link_libraries(stages_${stem} PRIVATE orpose_stage_mv_refine_synth)
  endif()
endforeach()
# sweep_* tests run real orpose commands as child processes: the `orpose`
# executable itself (its path as ORPOSE_EXE).
foreach(src ${ORPOSE_STAGE_TESTS})
  get_filename_component(stem ${src} NAME_WE)
  if(stem MATCHES "^sweep_")
    add_dependencies(stages_${stem} orpose)
    target_compile_definitions(stages_${stem} PRIVATE ORPOSE_EXE="$<TARGET_FILE:orpose>")
  endif()
endforeach()
# train_* tests link the training library (also in orpose_stages).
foreach(src ${ORPOSE_STAGE_TESTS})
  get_filename_component(stem ${src} NAME_WE)
  if(stem MATCHES "^train_")
    target_link_libraries(stages_${stem} PRIVATE orpose_stage_train orpose_datasets)
  endif()
endforeach()
