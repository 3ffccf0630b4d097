# Google Benchmark micro-benchmarks: the reference evaluator's throughput on the
# default scene, in float, double and long double, on one thread and on all cores, and the
# fixed-function llvmpipe per-frame time on the same samples.
#   cmake --build build --target bench          builds glparity_bench and runs it
#   ./build/bench/glparity_bench --benchmark_filter=Double
find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "glparity: Google Benchmark not found (Debian: libbenchmark-dev): the bench target is left out")
  return()
endif()
add_executable(glparity_bench bench_reference.cpp)
target_link_libraries(glparity_bench PRIVATE ${GLP_TOOL_LIBS} benchmark::benchmark)
target_compile_features(glparity_bench PRIVATE cxx_std_20)
add_custom_target(bench
  COMMAND glparity_bench --benchmark_counters_tabular=true
  DEPENDS glparity_bench
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  COMMENT "Running the glparity benchmarks"
  USES_TERMINAL)
