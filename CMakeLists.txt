cmake_minimum_required(VERSION 3.20)
project(rectsample VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Exact, fast, robust sampling of rectangular area lights")

if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(RECTSAMPLE_TOP_LEVEL ON)
else()
  set(RECTSAMPLE_TOP_LEVEL OFF)
endif()

option(RECTSAMPLE_BUILD_TESTS "Build the tests" ${RECTSAMPLE_TOP_LEVEL})
option(RECTSAMPLE_BUILD_BENCHMARKS "Build rectsample-bench (Google Benchmark)" ${RECTSAMPLE_TOP_LEVEL})
option(RECTSAMPLE_BUILD_EXAMPLES "Build the examples and tools" ${RECTSAMPLE_TOP_LEVEL})
option(RECTSAMPLE_BUILD_FUZZERS "Build the libFuzzer targets (clang only)" OFF)
option(RECTSAMPLE_BUILD_MITSUBA "Build the Mitsuba 3 emitter plugin" OFF)
option(RECTSAMPLE_INSTALL "Generate the install target" ${RECTSAMPLE_TOP_LEVEL})
option(RECTSAMPLE_WERROR "Treat warnings as errors in the project's own targets" OFF)

include(GNUInstallDirs)

# --- the library: header only, no dependency ---------------------------------------------
add_library(rectsample INTERFACE)
add_library(rectsample::rectsample ALIAS rectsample)
target_compile_features(rectsample INTERFACE cxx_std_17)
target_include_directories(rectsample INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)

# the reusable property-test harness and benchmark fixtures (headers under rectsample/testing/)
add_library(rectsample_testing INTERFACE)
add_library(rectsample::testing ALIAS rectsample_testing)
set_target_properties(rectsample_testing PROPERTIES EXPORT_NAME testing)
target_link_libraries(rectsample_testing INTERFACE rectsample)

# --- packaging: find_package(rectsample) against an install prefix or this build tree ----
include(CMakePackageConfigHelpers)
set(RECTSAMPLE_CMAKE_DIR ${CMAKE_INSTALL_DATADIR}/cmake/rectsample)
configure_package_config_file(cmake/rectsampleConfig.cmake.in
  ${PROJECT_BINARY_DIR}/rectsampleConfig.cmake INSTALL_DESTINATION ${RECTSAMPLE_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/rectsampleConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
export(TARGETS rectsample rectsample_testing NAMESPACE rectsample::
  FILE ${PROJECT_BINARY_DIR}/rectsampleTargets.cmake)
if(RECTSAMPLE_INSTALL)
  install(TARGETS rectsample rectsample_testing EXPORT rectsampleTargets)
  install(DIRECTORY include/rectsample DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT rectsampleTargets NAMESPACE rectsample:: DESTINATION ${RECTSAMPLE_CMAKE_DIR})
  install(FILES ${PROJECT_BINARY_DIR}/rectsampleConfig.cmake ${PROJECT_BINARY_DIR}/rectsampleConfigVersion.cmake
    DESTINATION ${RECTSAMPLE_CMAKE_DIR})
endif()

# --- project-internal warning set (never propagated to users) ----------------------------
add_library(rectsample_warnings INTERFACE)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(rectsample_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion)
  if(RECTSAMPLE_WERROR)
    target_compile_options(rectsample_warnings INTERFACE -Werror)
  endif()
endif()

# the registry of selectable methods shared by the tools and benchmarks (not installed)
add_library(rectsample_methods INTERFACE)
target_include_directories(rectsample_methods INTERFACE ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(rectsample_methods INTERFACE rectsample rectsample_testing)

if(RECTSAMPLE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(RECTSAMPLE_BUILD_EXAMPLES)
  add_subdirectory(tools)
  add_subdirectory(examples)
endif()
if(RECTSAMPLE_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(RECTSAMPLE_BUILD_FUZZERS)
  enable_testing()
  add_subdirectory(fuzz)
endif()
if(RECTSAMPLE_BUILD_MITSUBA)
  enable_testing()
  add_subdirectory(integrations/mitsuba3)
endif()
