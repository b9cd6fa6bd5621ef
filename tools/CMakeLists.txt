# rectsample-stress and rectsample-estimate: no dependency beyond the library
add_executable(rectsample-stress stress.cpp)
target_link_libraries(rectsample-stress PRIVATE rectsample_methods rectsample_warnings)
add_executable(rectsample-estimate estimate.cpp)
target_link_libraries(rectsample-estimate PRIVATE rectsample_methods rectsample_warnings)
install(TARGETS rectsample-stress rectsample-estimate OPTIONAL)
if(RECTSAMPLE_BUILD_TESTS)
  add_test(NAME stress_area_smoke COMMAND rectsample-stress --method area --precision float --count 20000 --json)
  # the five categories beyond the bank, by name and all at once, with the exact-frame option
  add_test(NAME stress_extended_smoke COMMAND rectsample-stress --method sr --precision float --category extended
                                              --axis-aligned --count 5000 --samples-per-config 100 --bias-configs 4)
  set_tests_properties(stress_extended_smoke PROPERTIES PASS_REGULAR_EXPRESSION
                       "axis-aligned lights.*\\| measure \\| elongated \\| near-edge \\| far \\| far-grazing \\| mixed \\|.*no hard failures")
  add_test(NAME stress_one_extended_category COMMAND rectsample-stress --method as-progressive --precision double
                                                     --category far-grazing --count 5000 --bias-configs 4 --json)
  set_tests_properties(stress_one_extended_category PROPERTIES PASS_REGULAR_EXPRESSION "\"category\":\"far-grazing\"")
  # --json carries every counter of the table, the (wi, uv) round trip's included
  add_test(NAME stress_json_counters COMMAND rectsample-stress --method sr --precision float --category typical
                                             --count 2000 --bias-configs 1 --json)
  set_tests_properties(stress_json_counters PROPERTIES LABELS tools PASS_REGULAR_EXPRESSION
                       "\"inverse_uv_tested\":[1-9][0-9]*,\"inverse_uv_off_1e-3\":[0-9]+,\"inverse_uv_unresolvable\":[0-9]+")
  add_test(NAME stress_list_methods COMMAND rectsample-stress --list-methods)
  set_tests_properties(stress_list_methods PROPERTIES LABELS tools PASS_REGULAR_EXPRESSION "^area\n(.+\n)*sr\n")
  add_test(NAME stress_rejects_unknown_category COMMAND rectsample-stress --category nosuch)
  set_tests_properties(stress_rejects_unknown_category PROPERTIES PASS_REGULAR_EXPRESSION "unknown category nosuch")
  add_test(NAME stress_rejects_unknown_method COMMAND rectsample-stress --method nosuch)
  add_test(NAME stress_rejects_bad_count COMMAND rectsample-stress --count -5)
  set_tests_properties(stress_rejects_unknown_method PROPERTIES PASS_REGULAR_EXPRESSION "unknown method nosuch")
  set_tests_properties(stress_rejects_bad_count PROPERTIES PASS_REGULAR_EXPRESSION "not a positive number")
  add_test(NAME estimate_default COMMAND rectsample-estimate --samples 16 --repeats 200)
  set_tests_properties(estimate_default PROPERTIES PASS_REGULAR_EXPRESSION "area +[0-9.e+-]+ +-?[0-9.]+e[-+][0-9]+")
  add_test(NAME estimate_rejects_degenerate_light COMMAND rectsample-estimate --edge-x 0,0,0)
  add_test(NAME estimate_rejects_nan COMMAND rectsample-estimate --point nan,0,0)
  set_tests_properties(estimate_rejects_degenerate_light PROPERTIES PASS_REGULAR_EXPRESSION "invalid light: rectangle has")
  set_tests_properties(estimate_rejects_nan PROPERTIES PASS_REGULAR_EXPRESSION "bad argument --point")
  set_tests_properties(stress_area_smoke stress_extended_smoke stress_one_extended_category stress_rejects_unknown_category
                       stress_rejects_unknown_method stress_rejects_bad_count estimate_default
                       estimate_rejects_degenerate_light estimate_rejects_nan PROPERTIES LABELS tools)
endif()
