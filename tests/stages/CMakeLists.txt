# Stage tests: one executable per file, tests/stages/<name>_test.cc -> stages_<name>_test,
# linked against the registry that ships (orpose_stages) and, by file-name
# prefix, what orpose_stages does not carry:
#   fusion_*, mv_refine_*, temporal_stage_*
#                               the rendered scene of stages/mv_refine/synthetic_scene.h
#   train_*                     the synthetic generator (datasets/): they render people
#   sweep_*                     the orpose executable itself (run as child processes; ORPOSE_EXE)
file(GLOB ORPOSE_STAGE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
foreach(src ${ORPOSE_STAGE_TESTS})
  get_filename_component(stem ${src} NAME_WE)
  orpose_test(stages_${stem} SOURCES ${src} DEPS orpose_stages orpose_test_stages)
  if(stem MATCHES "^(fusion|mv_refine|temporal_stage)_")
    target_link_libraries(stages_${stem} PRIVATE orpose_stage_mv_refine_synth)
  elseif(stem MATCHES "^train_")
    target_link_libraries(stages_${stem} PRIVATE orpose_datasets)
  elseif(stem MATCHES "^sweep_")
    add_dependencies(stages_${stem} orpose)
    target_compile_definitions(stages_${stem} PRIVATE ORPOSE_EXE="$<TARGET_FILE:orpose>")
  endif()
endforeach()
