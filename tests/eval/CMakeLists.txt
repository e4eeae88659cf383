# Quality on real photographs (../shared/data): run by .ci/run, not by ctest.
add_executable(stereocast-eval-disparity eval_disparity.cpp)
target_include_directories(stereocast-eval-disparity SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(stereocast-eval-disparity PRIVATE stereocast_encoder stereocast_warnings
                      opencv_core opencv_calib3d)
