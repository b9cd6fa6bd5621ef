# Render twice and compare. Run with cmake -P and:
#   RENDER, COMPARE   the renderer and rectsample-render-compare
#   SCENE             the scene;  DIR  a scratch directory;  NAME  a file prefix
#   A_ARGS, B_ARGS    extra arguments of the two renders (;-lists)
#   MODE              agree (within the per-pixel standard errors) | same (bitwise) | reference
#                     (B is the noise-free exact-unoccluded reference) | close (both noise-free:
#                     equal up to float rounding)
#   SCENE_B           optional: B renders this scene instead of SCENE
#   REL               optional: the relative tolerance of MODE close (default 1e-5)
# A method this build does not have yet makes the test print SKIPPED (see SKIP_REGULAR_EXPRESSION).
file(MAKE_DIRECTORY "${DIR}")
set(_scene_A "${SCENE}")
set(_scene_B "${SCENE}")
if(SCENE_B)
  set(_scene_B "${SCENE_B}")
endif()
foreach(side A B)
  set(_out "${DIR}/${NAME}-${side}.exr")
  set(_err "${DIR}/${NAME}-${side}-err.exr")
  execute_process(COMMAND ${RENDER} "${_scene_${side}}" --quiet --no-png -o "${_out}" --stderr-out "${_err}" ${${side}_ARGS}
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(rc EQUAL 2 AND err MATCHES "not in the library yet")
    message(STATUS "SKIPPED: ${err}")
    return()
  endif()
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "render ${side} failed (${rc}): ${err}")
  endif()
endforeach()
if(MODE STREQUAL "close")
  execute_process(COMMAND ${COMPARE} close "${DIR}/${NAME}-A.exr" "${DIR}/${NAME}-B.exr" ${REL} RESULT_VARIABLE rc)
elseif(MODE STREQUAL "same")
  execute_process(COMMAND ${COMPARE} same "${DIR}/${NAME}-A.exr" "${DIR}/${NAME}-B.exr" RESULT_VARIABLE rc)
elseif(MODE STREQUAL "reference")
  execute_process(COMMAND ${COMPARE} agree "${DIR}/${NAME}-A.exr" "${DIR}/${NAME}-A-err.exr" "${DIR}/${NAME}-B.exr" -
                  RESULT_VARIABLE rc)
else()
  execute_process(COMMAND ${COMPARE} agree "${DIR}/${NAME}-A.exr" "${DIR}/${NAME}-A-err.exr" "${DIR}/${NAME}-B.exr"
                          "${DIR}/${NAME}-B-err.exr" RESULT_VARIABLE rc)
endif()
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "images differ (${MODE})")
endif()
