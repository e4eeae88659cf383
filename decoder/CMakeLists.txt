# decoder: the receiver. Warp engine (occlusion-compatible order, reconstruction) and the
# head-tracked display model, stream access units to references. Depends on common and the
# bitstream: no OpenCV on the receiver.
option(STEREOCAST_FAST_PATHS "Use the optimised warp kernels (OFF: plain scalar versions only)" ON)

add_library(stereocast_decoder
  src/colour_tables.cpp
  src/composite.cpp
  src/hole_fill.cpp
  src/row_kernels.cpp
  src/decoder.cpp
  src/viewing_zone.cpp
  src/view_synthesis.cpp
  src/view_density.cpp
  src/resample.cpp
  src/fetch_backward.cpp
  src/fetch_backward_fast.cpp
  src/fetch_window.cpp
  src/back_projection.cpp
  src/delta_refinement.cpp
  src/display.cpp
  src/display_file.cpp
  src/exposure.cpp
  src/head_track.cpp
  src/hmd_track.cpp
  src/quilt.cpp
  src/stereo_layout.cpp
  src/unit_references.cpp
  src/occlusion_order.cpp
  src/warp.cpp
  src/warp_points.cpp
  src/warp_facets.cpp
  src/warp_reference.cpp
  src/warp_points_fast.cpp
  src/warp_facets_fast.cpp
  src/warp_facet_cells_fast.cpp
  src/task_pool.cpp
  src/receiver.cpp
  src/pose_prediction.cpp)
add_library(stereocast::decoder ALIAS stereocast_decoder)
target_include_directories(stereocast_decoder PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(stereocast_decoder PUBLIC stereocast_common stereocast_bitstream
                      PRIVATE stereocast_warnings
                      nlohmann_json::nlohmann_json)
# The fast kernels' row loops vectorise only when the compiler may evaluate both sides of a
# select (-fno-trapping-math); -ffp-contract=off keeps every value of the plain kernels and
# their fast twins bit-identical (no multiply-add fused in one and not in the other, whatever
# the target CPU flags). Neither changes what the code computes.
set_source_files_properties(src/warp_points.cpp src/warp_facets.cpp src/warp_points_fast.cpp
                            src/warp_facets_fast.cpp src/warp_facet_cells_fast.cpp
                            src/composite.cpp src/fetch_backward_fast.cpp src/fetch_window.cpp
                            PROPERTIES COMPILE_OPTIONS
                            "-fno-trapping-math;-ffp-contract=off;$<$<CXX_COMPILER_ID:Clang>:-Wno-bitwise-instead-of-logical;-Wno-bitwise-conditional-parentheses>")
# (The row kernels combine bools with & and | on purpose, so that both sides are evaluated and
# the loop vectorises; clang warns about exactly that.)
# The receiver's task pool.
target_link_libraries(stereocast_decoder PRIVATE Threads::Threads)
if(STEREOCAST_FAST_PATHS)
  target_compile_definitions(stereocast_decoder PRIVATE STEREOCAST_FAST_PATHS=1)
endif()

if(STEREOCAST_BUILD_TOOLS)
  add_executable(stereocast-dec tools/stereocast_dec.cpp tools/render_jobs.cpp
                 tools/live_receive.cpp)
  target_link_libraries(stereocast-dec PRIVATE stereocast_decoder stereocast_bitstream
                        stereocast_warnings stereocast_tool_support Threads::Threads
                        nlohmann_json::nlohmann_json)
  target_compile_definitions(stereocast-dec PRIVATE STEREOCAST_VERSION="${PROJECT_VERSION}")

  # The interactive viewer, where SDL2 is installed.
  find_package(SDL2 QUIET)
  if(SDL2_FOUND)
    add_executable(stereocast-view tools/stereocast_view.cpp tools/overlay_text.cpp
                   tools/live_receive.cpp)
    target_link_libraries(stereocast-view PRIVATE stereocast_decoder stereocast_bitstream
                          stereocast_warnings stereocast_tool_support SDL2::SDL2
                          nlohmann_json::nlohmann_json Threads::Threads)
    target_compile_definitions(stereocast-view PRIVATE STEREOCAST_VERSION="${PROJECT_VERSION}")
  else()
    message(STATUS "SDL2 not found: stereocast-view is not built")
  endif()
endif()
