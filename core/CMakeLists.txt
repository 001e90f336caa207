# hvcast::core: fields and their file formats, the molecule, series, backends, tools.
add_library(hvcast_core STATIC
  util/status.cpp
  util/text_source.cpp
  util/numbers.cpp
  util/log.cpp
  util/json_writer.cpp
  util/cli_args.cpp
  field/grid.cpp
  field/scalar_field.cpp
  field/cube_io.cpp
  chem/elements.cpp
  chem/molecule.cpp
  chem/atom_centres.cpp
  series/field_series.cpp
  data/builtin.cpp
  scene/scene.cpp
  scene/evaluator.cpp
  backend/backend.cpp
  backend/cpu_backend.cpp
  backend/thread_pool.cpp
  render/camera.cpp
  render/quality.cpp
  render/renderer.cpp
  image/image_io.cpp
)
add_library(hvcast::core ALIAS hvcast_core)
target_include_directories(hvcast_core PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(hvcast_core
  PUBLIC hvcast::kernels hvcast::proto spdlog::spdlog Threads::Threads
  PRIVATE ZLIB::ZLIB PNG::PNG PkgConfig::TURBOJPEG)
target_compile_definitions(hvcast_core
  PUBLIC HVCAST_HAVE_CUDA=$<IF:$<BOOL:${HVCAST_HAVE_CUDA}>,1,0>
  PRIVATE HVCAST_SOURCE_DATA_DIR="${HVCAST_SOURCE_DATA_DIR}")
if(HVCAST_HAVE_CUDA)
  target_sources(hvcast_core PRIVATE backend/cuda_backend.cu)
  target_link_libraries(hvcast_core PUBLIC CUDA::cudart_static)
endif()
hvcast_warnings(hvcast_core)

add_subdirectory(tools)
