# Benchmarks (Google Benchmark): not run by ctest; see the README's "Benchmarks" section.
find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "Google Benchmark not found: the benchmarks are not built")
  return()
endif()

add_executable(stereocast-bench-encoder bench_encoder.cpp)
target_link_libraries(stereocast-bench-encoder PRIVATE stereocast_encoder stereocast_bitstream
                      stereocast_synth stereocast_warnings benchmark::benchmark)

add_subdirectory(bitstream)
