# hvcast::server: the gRPC services, sessions, the frame pipeline; and hvcast-server.
add_library(hvcast_server STATIC
  device_pool.cpp
  scene_registry.cpp
  request_mapping.cpp
  frame_pipeline.cpp
  session.cpp
  service.cpp
  malformed_request_status.cpp
  upload_store.cpp
  upload_calls.cpp
  interact_stream.cpp
  frame_bytes.cpp
  reflection_v1.cpp
  metrics_text.cpp
  metrics_endpoint.cpp
  server.cpp
)
add_library(hvcast::server ALIAS hvcast_server)
target_include_directories(hvcast_server PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(hvcast_server PUBLIC hvcast::core hvcast::proto grpc++_reflection
  PRIVATE Boost::headers)
hvcast_warnings(hvcast_server)

add_executable(hvcast-server main.cpp)
target_link_libraries(hvcast-server PRIVATE hvcast::server)
hvcast_warnings(hvcast-server)

add_executable(hvcast-bench-stream tools/bench_stream.cpp)
target_link_libraries(hvcast-bench-stream PRIVATE hvcast::server)
hvcast_warnings(hvcast-bench-stream)

add_executable(hvcast-bench-upload tools/bench_upload.cpp)
target_link_libraries(hvcast-bench-upload PRIVATE hvcast::server hvcast::client_upload Boost::headers)
hvcast_warnings(hvcast-bench-upload)

add_executable(hvcast-soak tools/soak.cpp)
target_link_libraries(hvcast-soak PRIVATE hvcast::server)
hvcast_warnings(hvcast-soak)
