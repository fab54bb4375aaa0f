# Google Benchmark binaries: built with everything, run on demand
# (cmake --build build --target benchmark).
file(GLOB bench_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
if(bench_src)
  add_executable(gvgmap-benchmarks ${bench_src})
  target_link_libraries(gvgmap-benchmarks PRIVATE gvgmap-mapping gvgmap-sim benchmark::benchmark)
  target_compile_definitions(gvgmap-benchmarks PRIVATE
    GVGMAP_SHARED_DIR="${GVGMAP_SHARED_DIR}"
    GVGMAP_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    GVGMAP_SENA_RAWLOG="${GVGMAP_SENA_RAWLOG}")
  add_custom_target(benchmark
    COMMAND gvgmap-benchmarks --benchmark_repetitions=5
            --benchmark_report_aggregates_only=true
    DEPENDS gvgmap-benchmarks USES_TERMINAL)
endif()
