# hvcast::core: fields and their file formats, the molecule, series, backends, tools.
# Status/StatusOr, shared by core and the small libraries thin clients link.
add_library(hvcast_status STATIC util/status.cpp)
target_include_directories(hvcast_status PUBLIC "${PROJECT_SOURCE_DIR}")
hvcast_warnings(hvcast_status)

# hvcast::base: what every program shares, thin clients included: number and command-line
# parsing, the API token, protobuf JSON with located errors, a JSON writer.
find_package(OpenSSL REQUIRED)  # SHA-256 (libcrypto, which gRPC's TLS links anyway)
add_library(hvcast_base STATIC util/numbers.cpp util/cli_args.cpp util/api_token.cpp util/tool_main.cpp
  util/json_message.cpp util/json_writer.cpp util/sha256.cpp)
add_library(hvcast::base ALIAS hvcast_base)
target_include_directories(hvcast_base PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(hvcast_base PUBLIC hvcast_status protobuf::libprotobuf PRIVATE OpenSSL::Crypto)
hvcast_warnings(hvcast_base)

add_library(hvcast_core STATIC
  chem/wavefunction.cpp
  chem/molden_io.cpp
  chem/fchk_io.cpp
  chem/basis_evaluation.cpp
  chem/basis_overlap.cpp
  util/text_source.cpp
  util/log.cpp
  field/grid.cpp
  field/scalar_field.cpp
  field/cube_io.cpp
  chem/elements.cpp
  chem/molecule.cpp
  chem/atom_centres.cpp
  chem/rigid_fit.cpp
  series/world_grid.cpp
  series/field_series.cpp
  series/path_maxima.cpp
  series/manifest_files.cpp
  series/series_from_files.cpp
  series/density_atoms.cpp
  data/builtin.cpp
  scene/scene.cpp
  scene/made_scene.cpp
  scene/evaluator.cpp
  scene/look.cpp
  backend/backend.cpp
  backend/render_data.cpp
  backend/cpu_backend.cpp
  backend/thread_pool.cpp
  render/camera.cpp
  render/quality.cpp
  render/renderer.cpp
  render/value_bricks.cpp
  image/image_io.cpp
  audio/probe.cpp
  audio/string_voice.cpp
  audio/probe_sonifier.cpp
  audio/opus_codec.cpp
)
add_library(hvcast::core ALIAS hvcast_core)

# Ogg Opus files on libogg alone: thin clients save audio streams without the renderer.
add_library(hvcast_oggopus STATIC audio/ogg_opus.cpp)
add_library(hvcast::oggopus ALIAS hvcast_oggopus)
target_include_directories(hvcast_oggopus PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(hvcast_oggopus PUBLIC hvcast_status PkgConfig::OGG)
hvcast_warnings(hvcast_oggopus)
target_include_directories(hvcast_core PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(hvcast_core
  PUBLIC hvcast::kernels hvcast::schema hvcast_status hvcast_base spdlog::spdlog Threads::Threads
  PRIVATE ZLIB::ZLIB PNG::PNG PkgConfig::TURBOJPEG PkgConfig::OPUS hvcast::oggopus)
target_compile_definitions(hvcast_core
  PUBLIC HVCAST_HAVE_CUDA=$<IF:$<BOOL:${HVCAST_HAVE_CUDA}>,1,0>
  PRIVATE HVCAST_SOURCE_DATA_DIR="${HVCAST_SOURCE_DATA_DIR}")
if(HVCAST_HAVE_CUDA)
  target_sources(hvcast_core PRIVATE backend/cuda_backend.cu backend/nvjpeg_library.cpp)
  # nvJPEG is opened at run time (dlopen), never linked: the build needs neither its header nor
  # its library.
  target_link_libraries(hvcast_core PUBLIC CUDA::cudart_static PRIVATE ${CMAKE_DL_LIBS})
  # Line tables in the device code (the same machine code): ncu's source counters and
  # compute-sanitizer's reports then name the source line of a stall or a fault.
  target_compile_options(hvcast_core PRIVATE $<$<COMPILE_LANGUAGE:CUDA>:-lineinfo>)
endif()
hvcast_warnings(hvcast_core)

# The CPU backend's packet renderer (backend/packet/): one file built for x86-64-v4 (AVX-512)
# and one for x86-64-v3 (AVX2), the best the CPU has chosen at run time; elsewhere the scalar
# path renders. GCC on x86-64.
# The check after the build fails it if that file emitted an out-of-line copy of a shared
# function (which the linker could hand to baseline code).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_library(hvcast_packet OBJECT backend/packet/packet_render.cpp)
  add_library(hvcast_packet_avx2 OBJECT backend/packet/packet_render_avx2.cpp)
  # The AVX2 variant is the same packet code (packet_render.h) compiled for another ISA.
  target_link_libraries(hvcast_packet_avx2 PRIVATE hvcast_packet)
  foreach(packet hvcast_packet hvcast_packet_avx2)
    target_link_libraries(${packet} PRIVATE hvcast::kernels)
    hvcast_warnings(${packet})
  endforeach()
  # -Wno-maybe-uninitialized: GCC 12 warns inside its own gather intrinsics (_mm*_undefined_*).
  target_compile_options(hvcast_packet PRIVATE -march=x86-64-v4 -Wno-maybe-uninitialized)
  target_compile_options(hvcast_packet_avx2 PRIVATE -march=x86-64-v3 -Wno-maybe-uninitialized)
  target_sources(hvcast_core PRIVATE backend/packet/packet_dispatch.cpp
                                     $<TARGET_OBJECTS:hvcast_packet>
                                     $<TARGET_OBJECTS:hvcast_packet_avx2>)
  target_compile_definitions(hvcast_core PUBLIC HVCAST_HAVE_PACKETS=1)
  add_custom_command(TARGET hvcast_core POST_BUILD
    COMMAND ${CMAKE_COMMAND}
            "-DOBJECTS=$<TARGET_OBJECTS:hvcast_packet>;$<TARGET_OBJECTS:hvcast_packet_avx2>"
            -P "${PROJECT_SOURCE_DIR}/cmake/check_packet_symbols.cmake"
    VERBATIM)
else()
  target_compile_definitions(hvcast_core PUBLIC HVCAST_HAVE_PACKETS=0)
endif()

add_subdirectory(tools)
