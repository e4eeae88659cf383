# bitstream: the v1 stream format (spec/bitstream.md). Reading needs zstd, zlib (CRC-32) and
# libjpeg's decoder; the encoders (prediction, zstd, JPEG compression) are in the same library
# but in files of their own (*_write / *_encode), used by StreamWriter only.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
# The video profile (spec §13): x265 through libavcodec's wrapper, libavcodec's HEVC decoder;
# libavformat writes the base view into containers, muxes and demuxes the programme in them
# (spec/containers.md) and opens live transports.
pkg_check_modules(LIBAVCODEC REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil)
find_package(ZLIB REQUIRED)
find_package(JPEG REQUIRED)

add_library(stereocast_bitstream
  src/base_view.cpp
  src/chunk.cpp
  src/container_reader.cpp
  src/container_record.cpp
  src/container_writer.cpp
  src/delta_coding.cpp
  src/occlusion_coding.cpp
  src/elementary_units.cpp
  src/file_io.cpp
  src/hevc_decode.cpp
  src/hevc_encode.cpp
  src/hevc_structure.cpp
  src/hevc_track.cpp
  src/jpeg_decode.cpp
  src/jpeg_encode.cpp
  src/jpeg_structure.cpp
  src/md5.cpp
  src/plane_digest.cpp
  src/read_stream.cpp
  src/segment_parser.cpp
  src/stream_reader.cpp
  src/stream_writer.cpp
  src/syntax.cpp
  src/texture_lossless.cpp
  src/ts_demux.cpp
  src/unit_body.cpp
  src/video_planes.cpp
  src/video_rows.cpp
  src/video_writer.cpp
  src/zstd_frame.cpp)
add_library(stereocast::bitstream ALIAS stereocast_bitstream)
target_include_directories(stereocast_bitstream PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(stereocast_bitstream PUBLIC stereocast_common
                      PRIVATE stereocast_warnings PkgConfig::ZSTD ZLIB::ZLIB JPEG::JPEG
                              PkgConfig::LIBAVCODEC Threads::Threads)

add_subdirectory(tools)
