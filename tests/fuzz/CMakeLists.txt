# The reader's fuzzer (clang only): cmake -DCMAKE_CXX_COMPILER=clang++ -DSTEREOCAST_FUZZ=ON.
# The whole build then carries -fsanitize=fuzzer-no-link,address,undefined; this target links
# libFuzzer's main. Seed corpus: tests/conformance/*.scast; crashes go to regressions/.
add_executable(fuzz_read_stream fuzz_read_stream.cpp)
target_link_libraries(fuzz_read_stream PRIVATE stereocast_bitstream stereocast_warnings)
target_link_options(fuzz_read_stream PRIVATE -fsanitize=fuzzer)
