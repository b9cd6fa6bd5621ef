# rectsample-stress and rectsample-estimate: no dependency beyond the library
add_executable(rectsample-stress stress.cpp)
target_link_libraries(rectsample-stress PRIVATE rectsample_methods rectsample_warnings)
add_executable(rectsample-estimate estimate.cpp)
target_link_libraries(rectsample-estimate PRIVATE rectsample_methods rectsample_warnings)
install(TARGETS rectsample-stress rectsample-estimate OPTIONAL)
