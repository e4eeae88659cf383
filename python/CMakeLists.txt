# The Python module `stereocast` (pybind11): numpy arrays in and out of the encoder, the
# bitstream and the Decoder. Written to <build>/python, so PYTHONPATH=<build>/python finds it.
pybind11_add_module(stereocast_python
  src/module.cpp
  src/arrays.cpp
  src/views.cpp
  src/stream.cpp
  src/stream_objects.cpp
  src/decoder.cpp)
target_link_libraries(stereocast_python PRIVATE stereocast_encoder stereocast_decoder
                      stereocast_bitstream stereocast_common stereocast_warnings)
target_compile_definitions(stereocast_python PRIVATE STEREOCAST_VERSION="${PROJECT_VERSION}")
set_target_properties(stereocast_python PROPERTIES OUTPUT_NAME stereocast
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)

if(STEREOCAST_BUILD_TESTS)
  set(python_test_env "PYTHONPATH=${PROJECT_BINARY_DIR}/python"
                      "STEREOCAST_BUILD_DIR=${PROJECT_BINARY_DIR}")
  # The README's block as it is printed there, and the longer example (writing its images
  # into the build's python/ folder).
  add_test(NAME python.readme_example
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/readme_example.py)
  add_test(NAME python.example
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/examples/encode_and_view.py
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python.readme_example python.example PROPERTIES
                       ENVIRONMENT "${python_test_env}")
  # These make their data with stereocast-synth and compare with stereocast-dec.
  if(STEREOCAST_BUILD_TOOLS)
    foreach(test round_trip decoder errors)
      add_test(NAME python.${test}
               COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_${test}.py)
      set_tests_properties(python.${test} PROPERTIES ENVIRONMENT "${python_test_env}")
    endforeach()
  endif()
endif()
