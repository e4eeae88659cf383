# The readers' fuzzers (clang only): cmake -DCMAKE_CXX_COMPILER=clang++ -DSTEREOCAST_FUZZ=ON.
# The whole build then carries -fsanitize=fuzzer-no-link,address,undefined; each target links
# libFuzzer's main. Stream: seeds tests/conformance/*.scast, crashes kept in regressions/.
# Rig, display and track files: seeds in corpus/<name>/, crashes kept in regressions_<name>/.
function(stereocast_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN} stereocast_warnings)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

# The display and track readers with the display model they validate against, without the rest
# of the decoder: the fuzz build compiles only what it fuzzes (not the warp kernels).
set(decoder_src ${PROJECT_SOURCE_DIR}/decoder/src)
add_library(stereocast_fuzz_display_readers STATIC ${decoder_src}/display.cpp
            ${decoder_src}/display_file.cpp ${decoder_src}/head_track.cpp)
target_include_directories(stereocast_fuzz_display_readers PUBLIC ${PROJECT_SOURCE_DIR}/decoder/include)
target_link_libraries(stereocast_fuzz_display_readers PUBLIC stereocast_common
                      PRIVATE stereocast_warnings nlohmann_json::nlohmann_json)

stereocast_fuzzer(fuzz_read_stream stereocast_bitstream)
stereocast_fuzzer(fuzz_container stereocast_bitstream)
stereocast_fuzzer(fuzz_rig stereocast_common)
stereocast_fuzzer(fuzz_display stereocast_fuzz_display_readers)
stereocast_fuzzer(fuzz_track stereocast_fuzz_display_readers)
stereocast_fuzzer(fuzz_frame_pattern stereocast_common)
stereocast_fuzzer(fuzz_image_structure stereocast_common)
target_include_directories(fuzz_image_structure PRIVATE ${PROJECT_SOURCE_DIR}/common/src)
