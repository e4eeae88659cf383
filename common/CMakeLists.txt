# common: camera model, generalized disparity, image planes, errors, image I/O.
add_library(stereocast_common
  src/camera.cpp
  src/cpu_level.cpp
  src/frame_pattern.cpp
  src/geometry.cpp
  src/image_io.cpp
  src/image_metrics.cpp
  src/input_file.cpp
  src/json_error.cpp
  src/image_structure.cpp
  src/placement.cpp
  src/process_memory.cpp
  src/rig_file.cpp
  src/status.cpp)
add_library(stereocast::common ALIAS stereocast_common)
target_include_directories(stereocast_common PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(stereocast_common PRIVATE stereocast_warnings OpenImageIO::OpenImageIO
                      nlohmann_json::nlohmann_json)

# Header-only pieces the command-line tools share (CLI11 checks, --help and --version for the
# hand-parsed ones); not part of the library.
add_library(stereocast_tool_support INTERFACE)
target_include_directories(stereocast_tool_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/tools)
