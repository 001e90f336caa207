cmake_minimum_required(VERSION 3.25)
project(hvcast VERSION 0.1.0 DESCRIPTION "Visual-auditory streaming of quantum chemistry fields"
        LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HVCAST_WITH_CUDA "Build the CUDA backend where a CUDA compiler is found" ON)
option(HVCAST_BUILD_TESTS "Build the GoogleTest suites" ON)
# The libFuzzer targets (tests/fuzz/; scripts/fuzz.sh): with clang, every file instrumented for
# coverage and built with AddressSanitizer and UBSan.
option(HVCAST_FUZZ "Build the fuzz targets (clang only)" OFF)
if(HVCAST_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "HVCAST_FUZZ needs clang (libFuzzer); see scripts/fuzz.sh")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

include(cmake/HvcastCuda.cmake)
include(cmake/HvcastWarnings.cmake)

find_package(PkgConfig REQUIRED)
find_package(ZLIB REQUIRED)
find_package(PNG REQUIRED)
find_package(Threads REQUIRED)
find_package(spdlog REQUIRED)
find_package(Protobuf REQUIRED)
# Boost.Beast (headers only): the browser gateway's HTTP and WebSocket, the server's /metrics.
find_package(Boost 1.74 REQUIRED)
pkg_check_modules(GRPCPP REQUIRED IMPORTED_TARGET grpc++)
pkg_check_modules(TURBOJPEG REQUIRED IMPORTED_TARGET libturbojpeg)
pkg_check_modules(OPUS REQUIRED IMPORTED_TARGET opus)
pkg_check_modules(OGG REQUIRED IMPORTED_TARGET ogg)

# Where the built-in sample data lives; HVCAST_DATA_DIR in the environment overrides it.
set(HVCAST_SOURCE_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data")

add_subdirectory(proto)
add_subdirectory(kernels)
add_subdirectory(core)
add_subdirectory(server)
add_subdirectory(client)
include(cmake/CheckLayers.cmake)
include(cmake/CheckIncludes.cmake)

if(HVCAST_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
elseif(HVCAST_FUZZ)
  add_subdirectory(tests/fuzz)
endif()


# Every library and program of the product (tests are checked too where they are built).
set(hvcast_checked_targets hvcast_status hvcast_base hvcast_oggopus hvcast_schema hvcast_proto
  hvcast_kernels hvcast_packet hvcast_packet_avx2 hvcast_core hvcast-inspect hvcast-bench
  hvcast-render hvcast-sonify hvcast_server hvcast-server hvcast-bench-stream hvcast-soak
  hvcast_client_connection hvcast-client hvcast_web hvcast-web)
if(HVCAST_BUILD_TESTS)
  list(APPEND hvcast_checked_targets hvcast_core_tests hvcast_server_tests hvcast_web_tests)
endif()
hvcast_check_includes(${hvcast_checked_targets})

message(STATUS "hvcast: CUDA backend ${HVCAST_HAVE_CUDA} (architectures: ${CMAKE_CUDA_ARCHITECTURES})")
