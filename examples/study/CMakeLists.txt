# rectsample-study (issue 6): the analytic-mode tool (C++, the method registry) and the Python
# driver's tests. Added by the top level with add_subdirectory(examples/study); expects the
# target rectsample_methods (tools/methods.hpp) to exist.
add_executable(rectsample-study-analytic analytic.cpp)
target_link_libraries(rectsample-study-analytic PRIVATE rectsample_methods)
if(TARGET rectsample_warnings)
  target_link_libraries(rectsample-study-analytic PRIVATE rectsample_warnings)
endif()
install(TARGETS rectsample-study-analytic OPTIONAL)

# The driver is Python run by Debian's interpreter (numpy, pandas, statsmodels, matplotlib).
set(RECTSAMPLE_STUDY_PYTHON "/usr/bin/python3" CACHE FILEPATH "Python 3 with pandas, statsmodels, matplotlib")
# The renderer for the tiny real render test: the target when this build has it, else a path.
set(RECTSAMPLE_STUDY_RENDERER "" CACHE FILEPATH "rectsample-render for the study's render test (optional)")

if(RECTSAMPLE_BUILD_TESTS OR RECTSAMPLE_STUDY_TESTS)
  execute_process(COMMAND ${RECTSAMPLE_STUDY_PYTHON} -c "import numpy, pandas, statsmodels, matplotlib, scipy"
                  RESULT_VARIABLE _rss_py OUTPUT_QUIET ERROR_QUIET)
  if(NOT _rss_py EQUAL 0)
    message(STATUS "rectsample-study: tests not registered (${RECTSAMPLE_STUDY_PYTHON} lacks numpy/pandas/statsmodels/matplotlib)")
    return()
  endif()
  set(_rss_renderer "${RECTSAMPLE_STUDY_RENDERER}")
  if(NOT _rss_renderer AND TARGET rectsample-render)
    set(_rss_renderer "$<TARGET_FILE:rectsample-render>")
  endif()
  set(_rss_env
    "RECTSAMPLE_STUDY_ANALYTIC=$<TARGET_FILE:rectsample-study-analytic>"
    "RECTSAMPLE_STUDY_TEST_RENDERER=${_rss_renderer}"
    "RECTSAMPLE_STUDY_SCENES=${PROJECT_SOURCE_DIR}/examples/scenes"
    "RECTSAMPLE_STUDY_TMP=${CMAKE_CURRENT_BINARY_DIR}/test-tmp")
  foreach(_t analysis lemma pvalue resume shards report merge)
    add_test(NAME study.${_t}
             COMMAND ${RECTSAMPLE_STUDY_PYTHON} -m unittest -v tests.test_${_t}
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
    set_tests_properties(study.${_t} PROPERTIES LABELS study ENVIRONMENT "${_rss_env}" TIMEOUT 120)
  endforeach()
  set_tests_properties(study.merge PROPERTIES TIMEOUT 300)  # ten small reports
  # The study on a real Slurm scheduler (issue 24; tests/slurm_cluster.sh): installs slurm-wlm and munge
  # when missing, starts a private single-node cluster under the build folder, runs the tiny grid
  # through slurm-submit.sh, cancels and resubmits a task, checks the merge. About 1.5 min. Label
  # slurm; it runs only with RECTSAMPLE_SLURM_TEST=1 in the environment (scripts/test.sh sets it for
  # `ctest -L slurm` in build/ci) and as root, and is skipped, with a line saying why, otherwise.
  if(_rss_renderer)
    add_test(NAME study.slurm
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/slurm_cluster.sh ${CMAKE_CURRENT_BINARY_DIR}/slurm-test
                     ${_rss_renderer} ${PROJECT_SOURCE_DIR}/examples/scenes)
    set_tests_properties(study.slurm PROPERTIES LABELS slurm SKIP_RETURN_CODE 77 TIMEOUT 1200 RUN_SERIAL TRUE)
  endif()
  add_test(NAME study.rejects_missing_renderer
           COMMAND ${RECTSAMPLE_STUDY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/rectsample-study
                   --renderer /nonexistent/rectsample-render --out ${CMAKE_CURRENT_BINARY_DIR}/test-tmp/missing)
  set_tests_properties(study.rejects_missing_renderer PROPERTIES LABELS study
                       PASS_REGULAR_EXPRESSION "renderer not found: '/nonexistent/rectsample-render'")
endif()
