add_executable(hvcast-inspect inspect_main.cpp)
target_link_libraries(hvcast-inspect PRIVATE hvcast::core)
hvcast_warnings(hvcast-inspect)
