# bench_bitstream: parsing + decoding the planes of one 1920x1080 view, per plane coding.
add_executable(bench_bitstream bench_bitstream.cpp)
target_link_libraries(bench_bitstream PRIVATE benchmark::benchmark stereocast_bitstream
                      stereocast_conformance_scene stereocast_warnings)
