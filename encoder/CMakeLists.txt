# encoder: sparse correspondences -> dense generalized disparity -> reference views.
# Depends on common and on OpenCV (features2d, flann, calib3d, imgproc); the data model it
# fills (access_unit.h, in common) is header-only, so the library does not link the bitstream.
add_library(stereocast_encoder
  src/background_fill.cpp
  src/band_refinement.cpp
  src/census_cost.cpp
  src/delta_conversion.cpp
  src/dense_disparity.cpp
  src/dense_rows.cpp
  src/disparity_selection.cpp
  src/edge_aware_smoothing.cpp
  src/rectification.cpp
  src/encoder.cpp
  src/epipolar.cpp
  src/photo_consistency_repair.cpp
  src/segment_plane_repair.cpp
  src/sequence_encoder.cpp
  src/features.cpp
  src/sgm.cpp
  src/sgm_reference.cpp
  src/undistortion.cpp
  src/occlusion_layer.cpp
  src/exemplar_inpaint.cpp)
add_library(stereocast::encoder ALIAS stereocast_encoder)
target_include_directories(stereocast_encoder
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:include>
  # Internal headers, for the encoder's own tests.
  INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/src>)
target_include_directories(stereocast_encoder SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
# The row loops vectorise only when both sides of a select may be evaluated
# (-fno-trapping-math); -ffp-contract=off keeps every CPU level's sums bit-identical (no
# multiply-add fused at one level and not at another). Neither changes what the code computes.
set_source_files_properties(src/dense_rows.cpp
                            PROPERTIES COMPILE_OPTIONS "-fno-trapping-math;-ffp-contract=off")
target_link_libraries(stereocast_encoder PUBLIC stereocast_common
                      PRIVATE stereocast_warnings opencv_core opencv_imgproc opencv_features2d
                              opencv_flann opencv_calib3d opencv_ximgproc)

if(STEREOCAST_BUILD_TOOLS)
  # Videos through Debian's FFmpeg libraries; the library itself never sees a video file.
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET libavformat libavcodec libavutil libswscale)
  add_executable(stereocast-enc tools/stereocast_enc.cpp tools/enc_inputs.cpp
                 tools/enc_video_options.cpp tools/picture_source.cpp tools/video_reader.cpp)
  if(TARGET stereocast_bitstream)
    target_sources(stereocast-enc PRIVATE tools/enc_output.cpp)
  endif()
  target_link_libraries(stereocast-enc PRIVATE stereocast_encoder stereocast_warnings
                        stereocast_tool_support PkgConfig::FFMPEG)
  target_compile_definitions(stereocast-enc PRIVATE STEREOCAST_VERSION="${PROJECT_VERSION}")
  if(TARGET stereocast_bitstream)
    target_link_libraries(stereocast-enc PRIVATE stereocast_bitstream)
    target_compile_definitions(stereocast-enc PRIVATE STEREOCAST_HAVE_BITSTREAM=1)
  endif()
  # Videos, packings, ranges, timestamps and lenses end to end (the script makes its videos
  # with the ffmpeg tool, and skips without it). The top level enables testing after this
  # directory, so it is enabled here for the test to be listed.
  if(STEREOCAST_BUILD_TESTS)
    enable_testing()
    add_test(NAME cli.enc_video
             COMMAND bash ${PROJECT_SOURCE_DIR}/tests/cli/enc_video.sh ${PROJECT_BINARY_DIR})
  endif()
endif()
