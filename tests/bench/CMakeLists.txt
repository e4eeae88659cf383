# Benchmarks (Google Benchmark): not run by ctest; see the README's "Benchmarks" section.
find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "Google Benchmark not found: the benchmarks are not built")
  return()
endif()

add_executable(stereocast-bench-encoder bench_encoder.cpp)
target_link_libraries(stereocast-bench-encoder PRIVATE stereocast_encoder stereocast_bitstream
                      stereocast_synth stereocast_warnings benchmark::benchmark)

add_executable(bench_warp bench_warp.cpp)
target_link_libraries(bench_warp PRIVATE stereocast_decoder stereocast_synth stereocast_warnings
                      benchmark::benchmark Threads::Threads)
# The benchmark times the plain and fast kernels side by side: it needs their internal header.
target_include_directories(bench_warp PRIVATE ${PROJECT_SOURCE_DIR}/decoder/src)

add_subdirectory(bitstream)
