# samples: the synthetic scene renderer (exact δ, the backbone of testing) and its tool.
add_library(stereocast_synth
  synth/src/scene.cpp
  synth/src/texture.cpp
  synth/src/render.cpp
  synth/src/photo.cpp
  synth/src/motion.cpp
  synth/src/sequence.cpp
  synth/src/sequence_files.cpp)
add_library(stereocast::synth ALIAS stereocast_synth)
target_include_directories(stereocast_synth PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/synth/include)
target_link_libraries(stereocast_synth PUBLIC stereocast_common PRIVATE stereocast_warnings)

if(STEREOCAST_BUILD_TOOLS)
  add_executable(stereocast-synth tools/stereocast_synth.cpp tools/synth_demo.cpp
                 tools/synth_sequence.cpp tools/tool_steps.cpp)
  target_link_libraries(stereocast-synth PRIVATE stereocast_synth stereocast_decoder
                        stereocast_warnings nlohmann_json::nlohmann_json)
  target_compile_definitions(stereocast-synth PRIVATE STEREOCAST_VERSION="${PROJECT_VERSION}")
  if(STEREOCAST_BUILD_TESTS)
    enable_testing()  # the top level enables testing only after adding this directory
    add_test(NAME cli.synth_sequence
             COMMAND bash ${PROJECT_SOURCE_DIR}/tests/cli/synth_sequence.sh ${PROJECT_BINARY_DIR})
  endif()
endif()

# The README's library example, built with the project (and against the installed package by
# tests/consumer).
add_executable(library_example library_example.cpp)
target_link_libraries(library_example PRIVATE stereocast_encoder stereocast_bitstream
                      stereocast_decoder stereocast_warnings)

if(STEREOCAST_BUILD_TOOLS)
  add_executable(stereocast-report tools/stereocast_report.cpp)
  target_link_libraries(stereocast-report PRIVATE stereocast_synth stereocast_encoder
                        stereocast_bitstream stereocast_decoder stereocast_warnings)
  target_compile_definitions(stereocast-report PRIVATE STEREOCAST_VERSION="${PROJECT_VERSION}")
endif()
