# Examples with dependencies of their own: each skips itself with a status line when they are missing.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/render/CMakeLists.txt)
  add_subdirectory(render)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/study/CMakeLists.txt)
  add_subdirectory(study)
endif()
