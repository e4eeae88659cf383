# bench_bitstream: parsing + decoding the planes of one 1920x1080 view, per plane coding; the
# video profile at 1080p30 stereo (decode, playback through the Decoder, encode per preset).
add_executable(bench_bitstream bench_bitstream.cpp)
target_link_libraries(bench_bitstream PRIVATE benchmark::benchmark stereocast_bitstream
                      stereocast_decoder stereocast_synth stereocast_conformance_scene
                      stereocast_warnings)
