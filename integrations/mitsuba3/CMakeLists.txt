# integrations/mitsuba3: the `rectsample_rect` emitter plugin for Mitsuba 3, built against the
# PyPI wheels (mitsuba==3.9.1, drjit==1.5.0, nanobind==2.14.0) in a virtual environment made by
# integrations/mitsuba3/setup.sh. Used from the top level (add_subdirectory, option
# RECTSAMPLE_BUILD_MITSUBA) or on its own:
#   cmake -S integrations/mitsuba3 -B build/mitsuba && cmake --build build/mitsuba -j1
# The plugin lands in <build>/plugins/rectsample_rect.so; mi.file_resolver().prepend(<build>)
# makes it loadable. Skipped with one status line when the venv or a wheel is missing.
cmake_minimum_required(VERSION 3.20)
if(NOT DEFINED PROJECT_NAME)
  project(rectsample_mitsuba3 LANGUAGES CXX)
endif()

set(_rs_root "${CMAKE_CURRENT_LIST_DIR}/../..")
cmake_path(ABSOLUTE_PATH _rs_root NORMALIZE)
set(RECTSAMPLE_MITSUBA_PYTHON "${_rs_root}/build/mitsuba-venv/bin/python" CACHE FILEPATH
    "Python of the virtual environment holding the mitsuba/drjit/nanobind wheels (integrations/mitsuba3/setup.sh)")
option(RECTSAMPLE_MITSUBA_LLVM "Also build the llvm_ad_rgb variant of the plugin (Dr.Jit arrays as T)" ON)

if(NOT EXISTS "${RECTSAMPLE_MITSUBA_PYTHON}")
  message(STATUS "rectsample: no Mitsuba venv at ${RECTSAMPLE_MITSUBA_PYTHON} (run integrations/mitsuba3/setup.sh), skipping integrations/mitsuba3")
  return()
endif()

# Ask the venv's Python where the wheels are (the wheel's mitsubaConfig.cmake holds build-time
# paths and is not usable; everything needed is found from the package directories).
execute_process(
  COMMAND "${RECTSAMPLE_MITSUBA_PYTHON}" -c [=[
import importlib.util as u, os, sys
def d(n):
    s = u.find_spec(n)
    if s is None or not s.submodule_search_locations: sys.exit(1)
    return list(s.submodule_search_locations)[0]
m, j, n = d("mitsuba"), d("drjit"), d("nanobind")
import importlib.metadata as md
print(";".join([m, j, n, md.version("mitsuba"), md.version("drjit"), md.version("nanobind")]))
]=]
  OUTPUT_VARIABLE _rs_mi OUTPUT_STRIP_TRAILING_WHITESPACE
  RESULT_VARIABLE _rs_mi_rc ERROR_QUIET)
if(NOT _rs_mi_rc EQUAL 0)
  message(STATUS "rectsample: the venv's Python lacks mitsuba, drjit or nanobind (run integrations/mitsuba3/setup.sh), skipping integrations/mitsuba3")
  return()
endif()
list(GET _rs_mi 0 RS_MITSUBA_DIR)
list(GET _rs_mi 1 RS_DRJIT_DIR)
list(GET _rs_mi 2 RS_NANOBIND_DIR)
list(GET _rs_mi 3 RS_MITSUBA_VERSION)
list(GET _rs_mi 4 RS_DRJIT_VERSION)
list(GET _rs_mi 5 RS_NANOBIND_VERSION)
foreach(_f "${RS_MITSUBA_DIR}/include/mitsuba/render/emitter.h" "${RS_MITSUBA_DIR}/libmitsuba.so"
           "${RS_DRJIT_DIR}/include/drjit/array.h" "${RS_DRJIT_DIR}/libdrjit-core.so"
           "${RS_NANOBIND_DIR}/include/nanobind/intrusive/ref.h"
           "${RS_NANOBIND_DIR}/ext/robin_map/include/tsl/robin_map.h")
  if(NOT EXISTS "${_f}")
    message(STATUS "rectsample: ${_f} missing from the wheels, skipping integrations/mitsuba3")
    return()
  endif()
endforeach()
if(NOT RS_MITSUBA_VERSION STREQUAL "3.9.1" OR NOT RS_DRJIT_VERSION STREQUAL "1.5.0")
  message(WARNING "rectsample: built and tested against mitsuba 3.9.1 / drjit 1.5.0, found ${RS_MITSUBA_VERSION} / ${RS_DRJIT_VERSION}")
endif()
message(STATUS "rectsample: Mitsuba plugin against mitsuba ${RS_MITSUBA_VERSION}, drjit ${RS_DRJIT_VERSION}, nanobind ${RS_NANOBIND_VERSION} (${RS_MITSUBA_DIR})")

# the library itself: the parent's target, or the headers of this checkout
if(TARGET rectsample::rectsample)
  set(_rs_lib rectsample::rectsample)
else()
  add_library(rectsample_headers_mi INTERFACE)
  target_include_directories(rectsample_headers_mi INTERFACE "${_rs_root}/include")
  set(_rs_lib rectsample_headers_mi)
endif()

add_library(rectsample_rect MODULE src/rectsample_rect.cpp)
set_target_properties(rectsample_rect PROPERTIES
  PREFIX "" OUTPUT_NAME rectsample_rect
  LIBRARY_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/plugins"
  CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
  BUILD_RPATH "${RS_MITSUBA_DIR};${RS_DRJIT_DIR}")
target_include_directories(rectsample_rect SYSTEM PRIVATE
  "${RS_MITSUBA_DIR}/include" "${RS_DRJIT_DIR}/include"
  "${RS_NANOBIND_DIR}/include" "${RS_NANOBIND_DIR}/ext/robin_map/include")
target_include_directories(rectsample_rect PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/include")
# The wheel's own configuration: without these (and its instruction set) Dr.Jit's 3-float
# vectors have another layout than in libmitsuba.so and the scalar variant renders garbage.
target_compile_definitions(rectsample_rect PRIVATE
  MI_ENABLE_LLVM=1 MI_ENABLE_CUDA=1 MI_ENABLE_EMBREE=1 MI_ENABLE_AUTODIFF=1
  RECTSAMPLE_MITSUBA_LLVM=$<BOOL:${RECTSAMPLE_MITSUBA_LLVM}>)
target_compile_options(rectsample_rect PRIVATE -mavx2 -mfma -mf16c -mbmi -mbmi2 -mlzcnt
  -fno-strict-aliasing)
target_link_libraries(rectsample_rect PRIVATE ${_rs_lib}
  "${RS_MITSUBA_DIR}/libmitsuba.so" "${RS_DRJIT_DIR}/libdrjit-core.so"
  "${RS_DRJIT_DIR}/libdrjit-extra.so" "${RS_DRJIT_DIR}/libnanothread.so")

# the plugin's method names, from the registry (rectsample/methods.hpp: the entries that run on
# JIT arrays), for rectsample_mitsuba.py: <build>/methods.txt, one name per line
add_executable(rectsample_mitsuba_methods src/list_methods.cpp)
target_link_libraries(rectsample_mitsuba_methods PRIVATE ${_rs_lib})
set_target_properties(rectsample_mitsuba_methods PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
add_custom_command(OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/methods.txt"
  COMMAND rectsample_mitsuba_methods > "${CMAKE_CURRENT_BINARY_DIR}/methods.txt"
  DEPENDS rectsample_mitsuba_methods VERBATIM)
add_custom_target(rectsample_mitsuba_method_list ALL DEPENDS "${CMAKE_CURRENT_BINARY_DIR}/methods.txt")

# --- tests: pytest through the venv's Python, one CTest test per file, label `mitsuba` -----
# llvm_ad_rgb needs Dr.Jit pointed at LLVM >= 16 (Debian 12: libllvm19; its default LLVM 15 crashes)
find_file(RECTSAMPLE_LIBLLVM NAMES libLLVM.so.19.1 libLLVM-19.so libLLVM.so.18.1 libLLVM-18.so libLLVM-17.so
  libLLVM-16.so PATHS /usr/lib/x86_64-linux-gnu /usr/lib/llvm-19/lib /usr/lib/llvm-18/lib NO_DEFAULT_PATH)
set(_rs_env "RECTSAMPLE_MITSUBA_PLUGIN_DIR=${CMAKE_CURRENT_BINARY_DIR}"
            "RECTSAMPLE_MITSUBA_LLVM=$<BOOL:${RECTSAMPLE_MITSUBA_LLVM}>")
if(RECTSAMPLE_LIBLLVM)
  list(APPEND _rs_env "DRJIT_LIBLLVM_PATH=${RECTSAMPLE_LIBLLVM}")
else()
  message(STATUS "rectsample: no libLLVM >= 16 (Debian: libllvm19), the llvm_ad_rgb tests will skip")
endif()
# rectsample-render against Mitsuba 3 (test_render_reference.py): the renderer of a main build,
# build/ci by default (scripts/test.sh builds it first); without one those tests skip
set(RECTSAMPLE_RENDER "${_rs_root}/build/ci/examples/render/rectsample-render" CACHE FILEPATH
    "rectsample-render for the cross-check against Mitsuba 3")
list(APPEND _rs_env "RECTSAMPLE_RENDER=${RECTSAMPLE_RENDER}")
# (registered whenever the plugin is built: they need nothing but the venv)
enable_testing()
foreach(_t test_plugin test_render test_variance test_render_reference)
  add_test(NAME mitsuba.${_t}
    COMMAND "${RECTSAMPLE_MITSUBA_PYTHON}" -m pytest -q -p no:cacheprovider
            "${CMAKE_CURRENT_SOURCE_DIR}/tests/${_t}.py"
    WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
  set_tests_properties(mitsuba.${_t} PROPERTIES LABELS mitsuba ENVIRONMENT "${_rs_env}" TIMEOUT 1200)
endforeach()
