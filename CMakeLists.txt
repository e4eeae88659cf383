cmake_minimum_required(VERSION 3.25)
project(stereocast VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The Python module (python/) links the static libraries into a shared object.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(STEREOCAST_WERROR "Treat warnings in stereocast's own code as errors" ON)
option(STEREOCAST_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(STEREOCAST_BUILD_TESTS "Build the unit tests" ON)
option(STEREOCAST_BUILD_TOOLS "Build the command-line programs" ON)
option(STEREOCAST_FUZZ "Build the libFuzzer targets (clang; sanitizes the whole build)" OFF)
option(STEREOCAST_BUILD_BENCHMARKS "Build the benchmarks in tests/bench (Google Benchmark)" ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

if(STEREOCAST_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  # The chunk CRC would stop almost every mutation at the first chunk: fuzz builds skip it.
  add_compile_definitions(FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION)
  add_link_options(-fsanitize=address,undefined)
endif()

if(STEREOCAST_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# Warnings apply to our targets only (third-party headers are included as SYSTEM).
add_library(stereocast_warnings INTERFACE)
target_compile_options(stereocast_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wconversion -Wno-sign-conversion $<$<BOOL:${STEREOCAST_WERROR}>:-Werror>)
# GCC 12 reports false -Wrestrict positives inside libstdc++'s string concatenation at -O3
# (GCC bug 105329); the warning says nothing about our code there.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(stereocast_warnings INTERFACE -Wno-restrict)
endif()

find_package(nlohmann_json 3.10 REQUIRED)
find_package(OpenImageIO REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenCV 4.5 REQUIRED COMPONENTS core imgproc features2d flann calib3d ximgproc)

add_subdirectory(common)
add_subdirectory(bitstream)
add_subdirectory(decoder)
add_subdirectory(samples)
add_subdirectory(encoder)

# The Python module needs Python 3 and pybind11. Debian's python3 (the one python3-numpy is
# for) is preferred to another on the PATH unless Python3_EXECUTABLE names one. Sanitized
# builds leave it out by default: a sanitized module cannot be loaded into an unsanitized
# interpreter.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(pybind11_FOUND AND NOT STEREOCAST_SANITIZE AND NOT STEREOCAST_FUZZ)
  set(python_default ON)
else()
  set(python_default OFF)
endif()
option(STEREOCAST_BUILD_PYTHON "Build the Python module (python/; needs pybind11)" ${python_default})

if(STEREOCAST_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(STEREOCAST_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(STEREOCAST_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(STEREOCAST_BUILD_BENCHMARKS)
  add_subdirectory(tests/bench)
endif()

# ---- Installation: headers, libraries, tools, and the CMake package find_package(stereocast).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
foreach(part common bitstream encoder decoder)
  set_target_properties(stereocast_${part} PROPERTIES EXPORT_NAME ${part})
  install(DIRECTORY ${part}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endforeach()
# stereocast_warnings only carries compile options; static libraries name it as a link-only
# dependency, so it is exported too (its options do not reach consumers).
install(TARGETS stereocast_common stereocast_bitstream stereocast_encoder stereocast_decoder
                stereocast_warnings
        EXPORT stereocastTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
if(STEREOCAST_BUILD_TOOLS)
  install(TARGETS stereocast-enc stereocast-dec stereocast-inspect stereocast-synth
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(EXPORT stereocastTargets NAMESPACE stereocast::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/stereocast)
file(CONFIGURE OUTPUT ${PROJECT_BINARY_DIR}/stereocastConfig.cmake CONTENT [[
# stereocast's CMake package: targets stereocast::common, ::bitstream, ::encoder, ::decoder.
include(CMakeFindDependencyMacro)
find_dependency(Threads)
find_dependency(OpenImageIO)
find_dependency(nlohmann_json)
find_dependency(ZLIB)
find_dependency(JPEG)
find_dependency(OpenCV COMPONENTS core imgproc features2d flann calib3d ximgproc)
find_dependency(PkgConfig)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(LIBAVCODEC REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil)
include("${CMAKE_CURRENT_LIST_DIR}/stereocastTargets.cmake")
]] @ONLY)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/stereocastConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/stereocastConfig.cmake
              ${PROJECT_BINARY_DIR}/stereocastConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/stereocast)
