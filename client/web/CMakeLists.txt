# hvcast-web: the browser client's gateway (Boost.Beast for HTTP and WebSocket, the generated
# gRPC API toward the server) and the page it serves, built into the binary.

set(page_dir "${CMAKE_CURRENT_SOURCE_DIR}/page")
file(GLOB_RECURSE page_files RELATIVE "${page_dir}" CONFIGURE_DEPENDS
  "${page_dir}/*.html" "${page_dir}/*.js" "${page_dir}/*.css" "${page_dir}/*.svg")
list(SORT page_files)
list(TRANSFORM page_files PREPEND "${page_dir}/" OUTPUT_VARIABLE page_paths)
string(REPLACE ";" "|" page_file_list "${page_files}")  # one argument through the shell
set(page_cpp "${CMAKE_CURRENT_BINARY_DIR}/page_files.cpp")
add_custom_command(
  OUTPUT "${page_cpp}"
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${page_cpp} -DROOT=${page_dir} "-DFILES=${page_file_list}"
    -DNAMESPACE=hvc::web -P "${PROJECT_SOURCE_DIR}/cmake/EmbedFiles.cmake"
  DEPENDS ${page_paths} "${PROJECT_SOURCE_DIR}/cmake/EmbedFiles.cmake"
  COMMENT "embedding the browser page" VERBATIM)

add_library(hvcast_web STATIC
  wire.cpp
  input_checks.cpp
  gateway_stats.cpp
  grpc_calls_in_flight.cpp
  page_assets.cpp
  tab_bridge.cpp
  url_path.cpp
  http_session.cpp
  upload_chunk.cpp
  gateway.cpp
  "${page_cpp}"
)
add_library(hvcast::web ALIAS hvcast_web)
target_include_directories(hvcast_web PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(hvcast_web PUBLIC hvcast::client_connection Boost::headers spdlog::spdlog
  Threads::Threads)
hvcast_warnings(hvcast_web)

add_executable(hvcast-web main.cpp)
target_link_libraries(hvcast-web PRIVATE hvcast::web)
hvcast_warnings(hvcast-web)
