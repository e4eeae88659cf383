# Procedural test content and stream editing, shared by the conformance generator, the tests
# and the benchmark.
find_package(ZLIB REQUIRED)
add_library(stereocast_conformance_scene STATIC conformance_scene.cpp stream_surgery.cpp)
target_include_directories(stereocast_conformance_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stereocast_conformance_scene PUBLIC stereocast_bitstream
                      PRIVATE stereocast_warnings ZLIB::ZLIB)
