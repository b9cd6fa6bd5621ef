# rectsample-bench (Google Benchmark). Flags per the project's speed targets: -O2 -march=x86-64-v2;
# rectsample-bench-v3 adds the SIMD rows (std::experimental::native_simd<float>, -march=x86-64-v3).
find_package(benchmark CONFIG QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "rectsample: Google Benchmark not found, skipping rectsample-bench")
  return()
endif()
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-march=x86-64-v2 RECTSAMPLE_HAS_X86_64_V2)
check_cxx_compiler_flag(-march=x86-64-v3 RECTSAMPLE_HAS_X86_64_V3)
add_executable(rectsample-bench bench.cpp)
target_link_libraries(rectsample-bench PRIVATE rectsample_methods rectsample_warnings benchmark::benchmark)
target_compile_options(rectsample-bench PRIVATE -O2 $<$<BOOL:${RECTSAMPLE_HAS_X86_64_V2}>:-march=x86-64-v2>)
if(RECTSAMPLE_HAS_X86_64_V3)
  add_executable(rectsample-bench-v3 bench.cpp)
  target_link_libraries(rectsample-bench-v3 PRIVATE rectsample_methods rectsample_warnings benchmark::benchmark)
  target_compile_options(rectsample-bench-v3 PRIVATE -O2 -march=x86-64-v3)
  target_compile_definitions(rectsample-bench-v3 PRIVATE RECTSAMPLE_BENCH_SIMD)
endif()
if(RECTSAMPLE_BUILD_TESTS)
  # a smoke run: every benchmark once, very short (timing is not asserted anywhere)
  add_test(NAME bench_smoke COMMAND rectsample-bench --benchmark_min_time=0.001 --categories=typical)
  set_tests_properties(bench_smoke PROPERTIES LABELS benchmarks)
  # --benchmark_format=json: stdout is Google Benchmark's JSON (the ratio table goes to stderr),
  # its context names the processor
  add_test(NAME bench_json_format COMMAND sh -c "\"$<TARGET_FILE:rectsample-bench>\" --methods=area --categories=typical \
--benchmark_filter=area/sample1/typical/float --benchmark_min_time=0.001 --benchmark_format=json 2>/dev/null | \
python3 -c \"import json, sys; d = json.load(sys.stdin); assert d['context']['cpu_model'] and d['benchmarks'], d; \
print('json ok:', len(d['benchmarks']), 'benchmark(s) on', d['context']['cpu_model'])\"")
  set_tests_properties(bench_json_format PROPERTIES LABELS benchmarks)
  # the cost floors (floor.hpp; run only when named): every row once
  add_test(NAME bench_floor_smoke COMMAND rectsample-bench --methods=sr-floor,sr-floor-plain,as-floor --benchmark_min_time=0.001
                                          --categories=typical)
  set_tests_properties(bench_floor_smoke PROPERTIES LABELS benchmarks
                       PASS_REGULAR_EXPRESSION "sr-floor/sample1/typical/float.*as-floor|as-floor.*sr-floor/sample1/typical/float")
endif()
