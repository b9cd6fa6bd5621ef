# rectsample-render: the example glTF direct-lighting renderer (issue 5).
#
# Finds its own dependencies; when one is missing it prints one status line and
# returns without failing, so the library and its tests still build everywhere.
# Expects the target rectsample::rectsample to exist (the top-level project).

find_package(TinyGLTF CONFIG QUIET)
find_package(embree 3 CONFIG QUIET)
find_package(TBB CONFIG QUIET)
find_package(OpenImageIO 2.4 CONFIG QUIET)

set(_rsr_missing "")
if(NOT TinyGLTF_FOUND)
  list(APPEND _rsr_missing "tinygltf")
endif()
if(NOT embree_FOUND)
  list(APPEND _rsr_missing "embree 3")
endif()
if(NOT TBB_FOUND)
  list(APPEND _rsr_missing "oneTBB")
endif()
if(NOT OpenImageIO_FOUND)
  list(APPEND _rsr_missing "OpenImageIO")
endif()
if(NOT TARGET rectsample::rectsample)
  list(APPEND _rsr_missing "target rectsample::rectsample")
endif()
if(NOT TARGET rectsample::testing)
  list(APPEND _rsr_missing "target rectsample::testing")
endif()
if(_rsr_missing)
  string(REPLACE ";" ", " _rsr_missing "${_rsr_missing}")
  message(STATUS "rectsample-render: not built (missing: ${_rsr_missing})")
  return()
endif()

# Debian's OpenImageIO target lists /usr/include/opencv4, which may not exist:
# drop include directories that do not exist so that CMake does not refuse the target.
foreach(_prop INTERFACE_INCLUDE_DIRECTORIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES)
  get_target_property(_dirs OpenImageIO::OpenImageIO ${_prop})
  if(_dirs)
    set(_kept "")
    foreach(_d IN LISTS _dirs)
      if(_d MATCHES "^\\$<" OR EXISTS "${_d}")
        list(APPEND _kept "${_d}")
      endif()
    endforeach()
    set_target_properties(OpenImageIO::OpenImageIO PROPERTIES ${_prop} "${_kept}")
  endif()
endforeach()

add_executable(rectsample-render
  main.cpp
  gltf_load.cpp
  gltf_read.cpp
  gltf_materials.cpp
  gltf_lights.cpp
  emitters.cpp
  scene.cpp
  texture.cpp
  render.cpp
  embree_scene.cpp
  image_io.cpp)
target_compile_features(rectsample-render PRIVATE cxx_std_17)
# Instruction set. The renderer is an example built from source on the machine that runs it:
# x86-64-v3 (AVX2 + FMA, which turns on the samplers' 8-lane batch path, detail/pack8.hpp) where
# the compiler can target it and this CPU has AVX2, else x86-64-v2 where available, else the
# compiler's default. -DRSR_RENDER_ARCH=<value for -march> overrides ("" = compiler default).
include(CheckCXXCompilerFlag)
if(NOT DEFINED RSR_RENDER_ARCH)
  set(_rsr_arch "")
  check_cxx_compiler_flag(-march=x86-64-v3 RSR_CXX_HAS_X86_64_V3)
  check_cxx_compiler_flag(-march=x86-64-v2 RSR_CXX_HAS_X86_64_V2)
  execute_process(COMMAND grep -q avx2 /proc/cpuinfo RESULT_VARIABLE _rsr_no_avx2 OUTPUT_QUIET ERROR_QUIET)
  if(RSR_CXX_HAS_X86_64_V3 AND _rsr_no_avx2 EQUAL 0)
    set(_rsr_arch x86-64-v3)
  elseif(RSR_CXX_HAS_X86_64_V2)
    set(_rsr_arch x86-64-v2)
  endif()
  set(RSR_RENDER_ARCH "${_rsr_arch}" CACHE STRING "-march for rectsample-render (empty: compiler default)")
endif()
if(RSR_RENDER_ARCH)
  target_compile_options(rectsample-render PRIVATE -march=${RSR_RENDER_ARCH})
endif()
message(STATUS "rectsample-render: -march=${RSR_RENDER_ARCH}")
target_link_libraries(rectsample-render PRIVATE
  rectsample::rectsample rectsample::testing TinyGLTF::TinyGLTF embree TBB::tbb OpenImageIO::OpenImageIO)
# the project's warning set (and -Werror when RECTSAMPLE_WERROR), when the top level defines it
if(TARGET rectsample_warnings)
  target_link_libraries(rectsample-render PRIVATE rectsample_warnings)
elseif(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(rectsample-render PRIVATE -Wall -Wextra)
endif()

# test helper: compares images (agreement within noise, bitwise identity)
add_executable(rectsample-render-compare tests/compare.cpp)
target_compile_features(rectsample-render-compare PRIVATE cxx_std_17)
target_link_libraries(rectsample-render-compare PRIVATE OpenImageIO::OpenImageIO)
if(TARGET rectsample_warnings)
  target_link_libraries(rectsample-render-compare PRIVATE rectsample_warnings)
endif()

# the BRDFs' own properties (Catch2, like the library's tests; skipped without it)
find_package(Catch2 2.13 CONFIG QUIET)
if(Catch2_FOUND AND TARGET rectsample::testing)
  add_executable(rectsample-render-brdf-test tests/brdf_test.cpp)
  target_compile_features(rectsample-render-brdf-test PRIVATE cxx_std_17)
  target_link_libraries(rectsample-render-brdf-test PRIVATE rectsample::rectsample rectsample::testing Catch2::Catch2WithMain)
  if(TARGET rectsample_warnings)
    target_link_libraries(rectsample-render-brdf-test PRIVATE rectsample_warnings)
  endif()
  add_test(NAME render.brdf COMMAND rectsample-render-brdf-test)
  set_tests_properties(render.brdf PROPERTIES LABELS render)
endif()

include(${CMAKE_CURRENT_SOURCE_DIR}/tests/tests.cmake)
