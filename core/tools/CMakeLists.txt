add_executable(hvcast-inspect inspect_main.cpp)
target_link_libraries(hvcast-inspect PRIVATE hvcast::core)
hvcast_warnings(hvcast-inspect)

add_executable(hvcast-bench bench_main.cpp bench_render.cpp bench_audio.cpp bench_accuracy.cpp
  bench_series.cpp)
target_link_libraries(hvcast-bench PRIVATE hvcast::core)
hvcast_warnings(hvcast-bench)

add_executable(hvcast-render render_main.cpp)
target_link_libraries(hvcast-render PRIVATE hvcast::core)
hvcast_warnings(hvcast-render)

add_executable(hvcast-sonify sonify_main.cpp)
target_link_libraries(hvcast-sonify PRIVATE hvcast::core)
hvcast_warnings(hvcast-sonify)

add_executable(hvcast-fields fields_main.cpp)
target_link_libraries(hvcast-fields PRIVATE hvcast::core)
hvcast_warnings(hvcast-fields)
