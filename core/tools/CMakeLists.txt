add_executable(hvcast-inspect inspect_main.cpp)
target_link_libraries(hvcast-inspect PRIVATE hvcast::core)
hvcast_warnings(hvcast-inspect)

add_executable(hvcast-bench bench_main.cpp bench_render.cpp)
target_link_libraries(hvcast-bench PRIVATE hvcast::core)
hvcast_warnings(hvcast-bench)

add_executable(hvcast-render render_main.cpp)
target_link_libraries(hvcast-render PRIVATE hvcast::core)
hvcast_warnings(hvcast-render)
