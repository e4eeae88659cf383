# Procedural test content and stream editing, shared by the conformance generator, the tests
# and the benchmark.
find_package(ZLIB REQUIRED)
add_library(stereocast_conformance_scene STATIC conformance_scene.cpp stream_surgery.cpp)
target_include_directories(stereocast_conformance_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stereocast_conformance_scene PUBLIC stereocast_bitstream
                      PRIVATE stereocast_warnings ZLIB::ZLIB)

if(STEREOCAST_BUILD_TOOLS)
  add_executable(stereocast-inspect stereocast_inspect.cpp)
  target_link_libraries(stereocast-inspect PRIVATE stereocast_bitstream stereocast_warnings
                        stereocast_tool_support nlohmann_json::nlohmann_json)
  target_compile_definitions(stereocast-inspect PRIVATE STEREOCAST_VERSION="${PROJECT_VERSION}")

  add_executable(stereocast-conformance-gen conformance_gen.cpp)
  target_link_libraries(stereocast-conformance-gen PRIVATE stereocast_conformance_scene
                        stereocast_warnings nlohmann_json::nlohmann_json)
endif()

if(STEREOCAST_BUILD_TOOLS)
  add_executable(stereocast-plane-sizes plane_sizes.cpp)
  target_link_libraries(stereocast-plane-sizes PRIVATE stereocast_bitstream stereocast_warnings)
endif()

if(STEREOCAST_BUILD_TOOLS)
  # Between .scast and the containers (spec/containers.md).
  add_executable(stereocast-mux stereocast_mux.cpp)
  target_link_libraries(stereocast-mux PRIVATE stereocast_bitstream stereocast_warnings
                        stereocast_tool_support)
  target_compile_definitions(stereocast-mux PRIVATE STEREOCAST_VERSION="${PROJECT_VERSION}")
endif()

if(STEREOCAST_BUILD_TOOLS)
  # The fan-out of a live programme, with loss injection for tests (spec/containers.md §5).
  add_executable(stereocast-relay stereocast_relay.cpp)
  target_link_libraries(stereocast-relay PRIVATE stereocast_bitstream stereocast_warnings
                        nlohmann_json::nlohmann_json)
endif()
