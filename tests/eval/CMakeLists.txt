# Quality on real photographs (../shared/data): run by .ci/run, not by ctest.
add_executable(stereocast-eval-disparity eval_disparity.cpp)
target_include_directories(stereocast-eval-disparity SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(stereocast-eval-disparity PRIVATE stereocast_encoder stereocast_warnings
                      opencv_core opencv_calib3d)

find_package(OpenCV 4.5 REQUIRED COMPONENTS photo)
add_executable(stereocast-eval-views eval_views.cpp)
target_include_directories(stereocast-eval-views SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(stereocast-eval-views PRIVATE stereocast_encoder stereocast_bitstream
                      stereocast_decoder stereocast_warnings opencv_core opencv_imgproc opencv_photo)
