# hvcast-client: the thin client. It links the generated API and the Ogg writer only, never the
# renderer.
add_executable(hvcast-client main.cpp)
target_link_libraries(hvcast-client PRIVATE hvcast::proto hvcast::oggopus Threads::Threads)
target_include_directories(hvcast-client PRIVATE "${PROJECT_SOURCE_DIR}")
hvcast_warnings(hvcast-client)
