# rectsample tests: Catch2 v2 + rapidcheck. Labels let a user run one family:
#   ctest -L core | -L properties | -L harness | -L simd | -L bad-input | -L packaging ...
find_package(Catch2 2.13 CONFIG QUIET)
if(NOT Catch2_FOUND)
  message(STATUS "rectsample: Catch2 v2 not found, skipping the tests")
  return()
endif()
find_package(rapidcheck CONFIG QUIET)
include(Catch)

function(rectsample_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE rectsample::rectsample rectsample::testing rectsample_warnings Catch2::Catch2WithMain)
  target_compile_features(${name} PRIVATE cxx_std_20)
  catch_discover_tests(${name} PROPERTIES LABELS "${label}" DISCOVERY_TIMEOUT 60)
endfunction()

rectsample_test(test_core core test_core.cpp)
rectsample_test(test_harness harness test_harness.cpp)
rectsample_test(test_area_properties properties test_area_properties.cpp)
rectsample_test(test_bad_input bad-input test_bad_input.cpp)
rectsample_test(test_scale core test_scale.cpp)
rectsample_test(test_as as test_as.cpp)
rectsample_test(test_aa aa test_aa.cpp)
rectsample_test(test_as_aa_properties properties test_as_aa_properties.cpp)
rectsample_test(test_sr_properties properties test_sr_properties.cpp)
rectsample_test(test_floor benchmarks test_floor.cpp)  # benchmarks/dev/floor.hpp

# SIMD: std::experimental::native_simd<float> at x86-64-v3 (8 lanes) when the compiler can target it
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-march=x86-64-v3 RECTSAMPLE_HAS_X86_64_V3)
rectsample_test(test_simd simd test_simd.cpp)
rectsample_test(test_sr sr test_sr.cpp)
rectsample_test(test_registry registry test_registry.cpp)
rectsample_test(test_user_inputs inputs test_user_inputs.cpp)
if(RECTSAMPLE_HAS_X86_64_V3)
  # run only where the CPU has AVX2 (the test binary would SIGILL otherwise)
  execute_process(COMMAND grep -q avx2 /proc/cpuinfo RESULT_VARIABLE _no_avx2 OUTPUT_QUIET ERROR_QUIET)
  if(_no_avx2 EQUAL 0)
    target_compile_options(test_simd PRIVATE -march=x86-64-v3)
    target_compile_options(test_sr PRIVATE -march=x86-64-v3)
    target_compile_options(test_registry PRIVATE -march=x86-64-v3)
  endif()
endif()

if(rapidcheck_FOUND)
  rectsample_test(test_rapidcheck rapidcheck test_rapidcheck.cpp)
  target_link_libraries(test_rapidcheck PRIVATE rapidcheck rapidcheck_catch)
else()
  message(STATUS "rectsample: rapidcheck not found, skipping the rapidcheck properties")
endif()

add_subdirectory(${PROJECT_SOURCE_DIR}/integrations/glm ${CMAKE_CURRENT_BINARY_DIR}/glm)
if(TARGET rectsample::glm)
  rectsample_test(test_glm glm test_glm.cpp)
  target_link_libraries(test_glm PRIVATE rectsample::glm)
endif()

# the docs/testing.md example: a user's own sampler run through the installed harness
rectsample_test(test_user_sampler_example docs ${PROJECT_SOURCE_DIR}/examples/testing/my_sampler_test.cpp)

# --- packaging: a consumer via find_package against an install prefix, and one via add_subdirectory
set(_pkg ${CMAKE_CURRENT_BINARY_DIR}/packaging)
add_test(NAME packaging_install
  COMMAND ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix ${_pkg}/prefix)
set_tests_properties(packaging_install PROPERTIES LABELS packaging FIXTURES_SETUP rectsample_installed)
add_test(NAME packaging_find_package
  COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/packaging/find_package ${_pkg}/find_package
          --build-generator ${CMAKE_GENERATOR} --build-options -DCMAKE_PREFIX_PATH=${_pkg}/prefix -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
          --test-command consumer)
set_tests_properties(packaging_find_package PROPERTIES LABELS packaging FIXTURES_REQUIRED rectsample_installed)
add_test(NAME packaging_build_tree
  COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/packaging/find_package ${_pkg}/build_tree
          --build-generator ${CMAKE_GENERATOR} --build-options -Drectsample_DIR=${PROJECT_BINARY_DIR} -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
          --test-command consumer)
set_tests_properties(packaging_build_tree PROPERTIES LABELS packaging)
add_test(NAME packaging_add_subdirectory
  COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/packaging/add_subdirectory ${_pkg}/add_subdirectory
          --build-generator ${CMAKE_GENERATOR} --build-options -DRECTSAMPLE_SOURCE_DIR=${PROJECT_SOURCE_DIR} -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
          --test-command consumer)
set_tests_properties(packaging_add_subdirectory PROPERTIES LABELS packaging)

# --- every public header compiles on its own (nothing it uses comes from an earlier include):
# one translation unit per header, built by the test (not by the default build)
file(GLOB_RECURSE _public_headers RELATIVE ${PROJECT_SOURCE_DIR}/include CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/include/rectsample/*.hpp)
find_package(benchmark CONFIG QUIET)
set(_alone_sources)
foreach(_h IN LISTS _public_headers)
  if(_h STREQUAL "rectsample/testing/benchmark.hpp" AND NOT benchmark_FOUND)
    continue()
  endif()
  string(MAKE_C_IDENTIFIER ${_h} _id)
  set(_src ${CMAKE_CURRENT_BINARY_DIR}/header_alone/${_id}.cpp)
  file(CONFIGURE OUTPUT ${_src} CONTENT "#include <${_h}>\n#include <${_h}>  // and twice\n")
  list(APPEND _alone_sources ${_src})
endforeach()
add_library(rectsample_headers_alone OBJECT EXCLUDE_FROM_ALL ${_alone_sources})
target_link_libraries(rectsample_headers_alone PRIVATE rectsample::rectsample rectsample::testing rectsample_warnings Catch2::Catch2)
if(benchmark_FOUND)
  target_link_libraries(rectsample_headers_alone PRIVATE benchmark::benchmark)
endif()
target_compile_features(rectsample_headers_alone PRIVATE cxx_std_17)
list(LENGTH _alone_sources _n_alone)
add_test(NAME headers_compile_alone
  COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target rectsample_headers_alone)
set_tests_properties(headers_compile_alone PROPERTIES LABELS headers TIMEOUT 600)
message(STATUS "rectsample: headers_compile_alone covers ${_n_alone} public headers")
