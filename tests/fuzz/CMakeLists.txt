# Fuzzing (scripts/fuzz.sh): the bodies (fuzz_bodies.h) in one library that the libFuzzer
# programs and the ordinary test suite's replay of the corpora both link.
add_library(hvcast_fuzz_bodies STATIC fuzz_bodies.cpp)
target_link_libraries(hvcast_fuzz_bodies PUBLIC hvcast::server hvcast::web)
target_include_directories(hvcast_fuzz_bodies PUBLIC "${PROJECT_SOURCE_DIR}/tests")
hvcast_warnings(hvcast_fuzz_bodies)

if(HVCAST_FUZZ)
  foreach(body cube_reader scene_json request gateway wavefunction)
    add_executable(hvcast-fuzz-${body} fuzz_main.cpp)
    target_compile_definitions(hvcast-fuzz-${body} PRIVATE HVCAST_FUZZ_BODY=${body})
    target_link_libraries(hvcast-fuzz-${body} PRIVATE hvcast_fuzz_bodies)
    target_link_options(hvcast-fuzz-${body} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()

# Writes the request target's seeds (tests/data/fuzz/request/).
add_executable(hvcast-fuzz-seeds make_seeds.cpp)
target_link_libraries(hvcast-fuzz-seeds PRIVATE hvcast::proto)
