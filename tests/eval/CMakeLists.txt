# Quality on real photographs (../shared/data): run by .ci/run, not by ctest.
add_executable(stereocast-eval-disparity eval_disparity.cpp)
target_include_directories(stereocast-eval-disparity SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(stereocast-eval-disparity PRIVATE stereocast_encoder stereocast_warnings
                      opencv_core opencv_calib3d)

find_package(OpenCV 4.5 REQUIRED COMPONENTS photo)
add_executable(stereocast-eval-views eval_views.cpp ssim.cpp)
target_include_directories(stereocast-eval-views SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(stereocast-eval-views PRIVATE stereocast_encoder stereocast_bitstream
                      stereocast_decoder stereocast_warnings opencv_core opencv_imgproc opencv_photo)

# Rate against synthesised-view quality for the stream's codings (docs/video_rd.md).
add_executable(stereocast-eval-video-rd eval_video_rd.cpp video_rd_metrics.cpp video_rd_plot.cpp
                                        video_rd_sources.cpp ssim.cpp)
target_include_directories(stereocast-eval-video-rd SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(stereocast-eval-video-rd PRIVATE stereocast_encoder stereocast_bitstream
                      stereocast_decoder stereocast_synth stereocast_warnings opencv_core
                      opencv_imgproc)

# δ over time: from scratch against SequenceEncoder, on a synthetic sequence and on EuRoC.
add_executable(stereocast-eval-temporal eval_temporal.cpp)
target_link_libraries(stereocast-eval-temporal PRIVATE stereocast_encoder stereocast_synth
                      stereocast_warnings)
