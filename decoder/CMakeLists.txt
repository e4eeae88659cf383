# decoder: the receiver. Warp engine (occlusion-compatible order, reconstruction) and the
# head-tracked display model. Depends on common only: no OpenCV on the receiver.
option(STEREOCAST_FAST_PATHS "Use the optimised warp kernels (OFF: plain scalar versions only)" ON)

add_library(stereocast_decoder
  src/composite.cpp
  src/display.cpp
  src/display_file.cpp
  src/exposure.cpp
  src/head_track.cpp
  src/stereo_layout.cpp
  src/occlusion_order.cpp
  src/warp.cpp
  src/warp_points.cpp
  src/warp_facets.cpp
  src/warp_reference.cpp)
add_library(stereocast::decoder ALIAS stereocast_decoder)
target_include_directories(stereocast_decoder PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(stereocast_decoder PUBLIC stereocast_common PRIVATE stereocast_warnings
                      nlohmann_json::nlohmann_json)
if(STEREOCAST_FAST_PATHS)
  target_compile_definitions(stereocast_decoder PRIVATE STEREOCAST_FAST_PATHS=1)
endif()
