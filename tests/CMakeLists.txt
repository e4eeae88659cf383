find_package(GTest REQUIRED)
find_package(ZLIB REQUIRED)  # test_image_io writes PNG headers by hand
include(GoogleTest)

# One executable per part keeps rebuilds small; gtest_discover_tests makes each TEST a ctest.
function(stereocast_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest_main stereocast_warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

stereocast_test(test_common unit/test_camera.cpp unit/test_image_io.cpp unit/test_status.cpp
                unit/test_input_file.cpp unit/test_frame_pattern.cpp
                unit/test_rig_file.cpp)
target_link_libraries(test_common PRIVATE stereocast_common OpenImageIO::OpenImageIO ZLIB::ZLIB)

stereocast_test(test_synth unit/test_synth.cpp unit/test_synth_sequence.cpp
                unit/test_synth_sequence_files.cpp)
target_link_libraries(test_synth PRIVATE stereocast_synth)

stereocast_test(test_decoder unit/test_occlusion_order.cpp unit/test_warp.cpp
                unit/test_display.cpp unit/test_head_tracking.cpp
                unit/test_composite.cpp unit/test_display_file.cpp
                unit/test_stereo_layout.cpp unit/test_view_synthesis.cpp
                unit/test_decoder_api.cpp unit/test_quilt.cpp unit/test_hmd_track.cpp
                unit/test_viewing_zone.cpp unit/test_hole_fill.cpp
                unit/test_occlusion_layer_stream.cpp)
target_link_libraries(test_decoder PRIVATE stereocast_decoder stereocast_synth)
target_compile_definitions(test_decoder PRIVATE STEREOCAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Evaluations: programs that measure, run by .ci/run (not unit tests).
add_executable(stereocast-eval-head-motion eval/head_motion_range.cpp)
target_link_libraries(stereocast-eval-head-motion PRIVATE stereocast_decoder stereocast_encoder
                      stereocast_synth
                      stereocast_warnings)

stereocast_test(test_bitstream unit/test_bitstream.cpp unit/test_bitstream_corruption.cpp
                unit/test_bitstream_conformance.cpp unit/test_bitstream_prediction.cpp
                unit/test_bitstream_process.cpp)
target_link_libraries(test_bitstream PRIVATE stereocast_bitstream stereocast_conformance_scene
                      nlohmann_json::nlohmann_json)
# The predictors' plain definition is tested against their fast reconstruction (internal).
target_include_directories(test_bitstream PRIVATE ${PROJECT_SOURCE_DIR}/bitstream/src)
target_compile_definitions(test_bitstream PRIVATE
  STEREOCAST_CONFORMANCE_DIR="${PROJECT_SOURCE_DIR}/tests/conformance"
  STEREOCAST_FUZZ_REGRESSIONS_DIR="${PROJECT_SOURCE_DIR}/tests/fuzz/regressions")

stereocast_test(test_encoder unit/test_encoder_sgm.cpp unit/test_encoder_pipeline.cpp
                unit/test_encoder_inputs.cpp unit/test_encoder_rectification.cpp
                unit/test_encoder_fast_kernels.cpp unit/test_encoder_undistortion.cpp
                unit/test_sequence_encoder.cpp)
target_link_libraries(test_encoder PRIVATE stereocast_encoder stereocast_synth)

add_subdirectory(eval)

# The fast warp kernels against their plain twins; they are internal to the decoder.
stereocast_test(test_warp_fast unit/test_warp_fast.cpp)
target_link_libraries(test_warp_fast PRIVATE stereocast_decoder stereocast_synth)
target_include_directories(test_warp_fast PRIVATE ${PROJECT_SOURCE_DIR}/decoder/src)

# The command-line chain end to end (needs the tools).
if(STEREOCAST_BUILD_TOOLS)
  add_test(NAME cli.pipeline
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/pipeline.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  add_test(NAME library_example.matches_decoder
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/library_example.sh ${PROJECT_BINARY_DIR})
  add_test(NAME cli.multiview
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/multiview.sh ${PROJECT_BINARY_DIR})
  add_test(NAME cli.video_profile
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/video_profile.sh ${PROJECT_BINARY_DIR})
  add_test(NAME cli.containers
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/containers.sh ${PROJECT_BINARY_DIR})
  # Live programmes on the loopback (spec/containers.md §5): serial, so that their real-time
  # senders and receivers do not compete with other tests for the 2 cores.
  add_test(NAME live.relay_8_receivers
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/live/relay_receivers.sh ${PROJECT_BINARY_DIR})
  add_test(NAME live.bad_input
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/live/bad_input.sh ${PROJECT_BINARY_DIR})
  set_tests_properties(live.relay_8_receivers live.bad_input PROPERTIES RUN_SERIAL TRUE TIMEOUT 240)
  add_test(NAME cli.hostile
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/hostile.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
endif()

# find_package(stereocast) from another project, against the installed package.
if(STEREOCAST_BUILD_TOOLS)
  add_test(NAME install.consumer
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
endif()

# The rendering conformance point of the bitstream suite (spec/conformance.md).
stereocast_test(test_bitstream_render unit/test_bitstream_render_conformance.cpp)
target_link_libraries(test_bitstream_render PRIVATE stereocast_bitstream stereocast_decoder)
target_include_directories(test_bitstream_render PRIVATE ${PROJECT_SOURCE_DIR}/tests/conformance)
target_compile_definitions(test_bitstream_render PRIVATE
  STEREOCAST_CONFORMANCE_DIR="${PROJECT_SOURCE_DIR}/tests/conformance")
add_executable(stereocast-conformance-render conformance/render_refs.cpp)
target_link_libraries(stereocast-conformance-render PRIVATE stereocast_bitstream stereocast_decoder
                      stereocast_warnings)

# Head-pose prediction (latency compensation) on synthetic and sample head tracks.
stereocast_test(test_pose_prediction unit/test_pose_prediction.cpp)
target_link_libraries(test_pose_prediction PRIVATE stereocast_decoder)
target_compile_definitions(test_pose_prediction PRIVATE STEREOCAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Containers (spec/containers.md): the record, the NAL framing and the SEI, internal.
stereocast_test(test_container_record unit/test_container_record.cpp)
target_link_libraries(test_container_record PRIVATE stereocast_bitstream)
target_include_directories(test_container_record PRIVATE ${PROJECT_SOURCE_DIR}/bitstream/src)

# The video profile (spec §13): HEVC planes, random access and damage.
stereocast_test(test_bitstream_video unit/test_bitstream_video.cpp)
target_link_libraries(test_bitstream_video PRIVATE stereocast_bitstream stereocast_synth)
target_include_directories(test_bitstream_video PRIVATE ${PROJECT_SOURCE_DIR}/bitstream/src)

# The encoder's occlusion layer on synthetic scenes (the background rendered alone is the truth).
stereocast_test(test_occlusion_layer unit/test_occlusion_layer.cpp)
target_link_libraries(test_occlusion_layer PRIVATE stereocast_encoder stereocast_synth)

# Every entry of the row-kernel table at every CPU level against the baseline entry.
# Magnified views synthesised at the references' density (decoder/src/view_density.h).
stereocast_test(test_view_density unit/test_view_density.cpp)
target_link_libraries(test_view_density PRIVATE stereocast_decoder stereocast_synth)
target_include_directories(test_view_density PRIVATE ${PROJECT_SOURCE_DIR}/decoder/src)

stereocast_test(test_row_kernels unit/test_row_kernels.cpp)
target_link_libraries(test_row_kernels PRIVATE stereocast_decoder)
target_include_directories(test_row_kernels PRIVATE ${PROJECT_SOURCE_DIR}/decoder/src)

# The video profile's row loops at every CPU level against their plain definitions.
stereocast_test(test_video_rows unit/test_video_rows.cpp)
target_link_libraries(test_video_rows PRIVATE stereocast_bitstream)
target_include_directories(test_video_rows PRIVATE ${PROJECT_SOURCE_DIR}/bitstream/src)
