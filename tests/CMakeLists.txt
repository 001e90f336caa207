find_package(GTest REQUIRED)
include(GoogleTest)

# One test binary per layer keeps link time low on 2-core machines.
add_executable(hvcast_core_tests
  core/util/status_test.cpp
  core/util/cli_args_test.cpp
  core/util/numbers_test.cpp
  core/util/json_message_test.cpp
  core/util/api_token_test.cpp
  core/field/grid_test.cpp
  core/field/cube_reader_test.cpp
  core/field/cube_writer_test.cpp
  core/chem/molecule_test.cpp
  core/chem/atom_centres_test.cpp
  core/series/field_series_test.cpp
  core/series/world_grid_test.cpp
  core/series/series_from_files_test.cpp
  core/chem/rigid_fit_test.cpp
  core/chem/wavefunction_io_test.cpp
  core/chem/basis_evaluation_test.cpp
  core/chem/esp_test.cpp
  core/backend/backend_test.cpp
  core/backend/distance_transform_test.cpp
  core/backend/light_sweep_test.cpp
  core/backend/render_outputs_test.cpp
  core/backend/nvjpeg_library_test.cpp
  core/backend/node_ops_test.cpp
  core/backend/node_batch_test.cpp
  core/backend/resident_volumes_test.cpp
  core/backend/warp_blend_test.cpp
  core/backend/packet/packet_render_test.cpp
  core/scene/scene_test.cpp
  core/scene/evaluator_test.cpp
  core/tools/inspect_cli_test.cpp
  core/tools/render_cli_test.cpp
  core/render/camera_test.cpp
  core/render/renderer_test.cpp
  core/render/hard_cases_test.cpp
  core/render/optics_test.cpp
  core/render/value_bricks_test.cpp
  core/image/image_io_test.cpp
  core/audio/probe_test.cpp
  core/audio/string_voice_test.cpp
  core/tools/sonify_cli_test.cpp
  core/tools/fields_cli_test.cpp
  kernels/plucked_string_test.cpp
  kernels/fast_math_test.cpp
  kernels/yuv420_test.cpp
  core/hard_cases/hard_cases_test.cpp
  kernels/grid_index_test.cpp
  kernels/trilinear_test.cpp
  kernels/light_sweep_test.cpp
  kernels/ray_box_test.cpp
  kernels/ray_march_test.cpp
  kernels/compositing_test.cpp
  kernels/optics_test.cpp
  kernels/sphere_trace_test.cpp
  kernels/sin_pi_test.cpp
  kernels/distance_transform_1d_test.cpp
)
set_source_files_properties(kernels/fast_math_test.cpp PROPERTIES COMPILE_OPTIONS "-ffast-math")
target_link_libraries(hvcast_core_tests PRIVATE hvcast::core hvcast::oggopus GTest::gtest_main ZLIB::ZLIB
  PkgConfig::TURBOJPEG)
target_include_directories(hvcast_core_tests PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}")
target_compile_definitions(hvcast_core_tests PRIVATE
  HVCAST_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  HVCAST_TOOLS_DIR="$<TARGET_FILE_DIR:hvcast-inspect>")
add_dependencies(hvcast_core_tests hvcast-inspect hvcast-render hvcast-sonify hvcast-fields)
hvcast_warnings(hvcast_core_tests)
gtest_discover_tests(hvcast_core_tests DISCOVERY_TIMEOUT 60)

add_subdirectory(fuzz)

# End-to-end tests of the streaming service over real gRPC (loopback ports the OS picks).
add_executable(hvcast_server_tests
  server/service_test.cpp
  server/bad_input_test.cpp
  server/hardening_test.cpp
  server/upload_test.cpp
  server/tls_test.cpp
  server/stream_outbox_test.cpp
  server/frame_bytes_test.cpp
  server/metrics_test.cpp
  server/replica_test.cpp
  server/device_pool_test.cpp
  server/tools/bench_stream_cli_test.cpp
  fuzz/replay_test.cpp
  client/client_cli_test.cpp
)
add_dependencies(hvcast_server_tests hvcast-client hvcast-soak hvcast-bench-stream)
target_link_libraries(hvcast_server_tests PRIVATE hvcast::server Boost::headers hvcast::oggopus hvcast::client_upload hvcast_fuzz_bodies
  GTest::gtest_main)
target_include_directories(hvcast_server_tests PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}")
target_compile_definitions(hvcast_server_tests PRIVATE
  HVCAST_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  HVCAST_TOOLS_DIR="$<TARGET_FILE_DIR:hvcast-client>"
  HVCAST_SERVER_TOOLS_DIR="$<TARGET_FILE_DIR:hvcast-soak>")
hvcast_warnings(hvcast_server_tests)
gtest_discover_tests(hvcast_server_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)

# The browser client's gateway: wire format, outbox, page files, and end to end against a real
# server (the page itself is tested in a real browser: tests/client/web/browser/).
add_executable(hvcast_web_tests
  client/web/wire_test.cpp
  client/web/url_path_test.cpp
  client/web/tab_outbox_test.cpp
  client/web/page_assets_test.cpp
  client/web/gateway_test.cpp
  client/web/gateway_hardening_test.cpp
  client/web/input_checks_test.cpp
  client/web/gateway_upload_test.cpp
  client/web/grpc_calls_in_flight_test.cpp
)
target_link_libraries(hvcast_web_tests PRIVATE hvcast::web hvcast::server hvcast::client_upload
  GTest::gtest_main)
target_include_directories(hvcast_web_tests PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}")
target_compile_definitions(hvcast_web_tests PRIVATE
  HVCAST_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  HVCAST_TOOLS_DIR="$<TARGET_FILE_DIR:hvcast-web>")
add_dependencies(hvcast_web_tests hvcast-web)
hvcast_warnings(hvcast_web_tests)
gtest_discover_tests(hvcast_web_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)

# The page in Debian's Chromium (puppeteer-core from npm: `npm ci` in tests/client/web/browser,
# which scripts/test.sh runs). Skips, saying why, where the browser or the package is missing.
find_program(HVCAST_NODE node)
set(browser_tests_dir "${CMAKE_CURRENT_SOURCE_DIR}/client/web/browser")
if(HVCAST_NODE)
  add_test(NAME BrowserClient.InChromium COMMAND "${HVCAST_NODE}" page.test.mjs
    WORKING_DIRECTORY "${browser_tests_dir}")
else()
  add_test(NAME BrowserClient.InChromium
    COMMAND sh -c "echo 'SKIP: the browser tests need Node.js (node), which is not on PATH'; exit 77")
endif()
if(HVCAST_NODE)
  add_test(NAME BrowserClient.PageSha256 COMMAND "${HVCAST_NODE}" --test sha256.test.mjs
    WORKING_DIRECTORY "${browser_tests_dir}")
endif()
set_tests_properties(BrowserClient.InChromium PROPERTIES
  ENVIRONMENT "HVCAST_BIN_DIR=${PROJECT_BINARY_DIR}"
  SKIP_RETURN_CODE 77 TIMEOUT 300 RUN_SERIAL TRUE)

# The Python client against a real server (pytest; tests/client/python starts the server from
# this build). Skips, saying why, where Python's grpcio or pytest is missing.
set(python_check "import grpc, google.protobuf, pytest")
add_test(NAME PythonClient.Pytest
  COMMAND sh -c "\"$1\" -c '${python_check}' 2>/dev/null || { echo \"SKIP: the Python client's tests need python3-grpcio, python3-protobuf and python3-pytest for $1\"; exit 77; }; exec \"$1\" -m pytest -q -p no:cacheprovider \"$2\""
    sh "${HVCAST_PYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/client/python")
set_tests_properties(PythonClient.Pytest PROPERTIES
  ENVIRONMENT "HVCAST_BIN_DIR=${PROJECT_BINARY_DIR}"
  SKIP_RETURN_CODE 77 TIMEOUT 600 RUN_SERIAL TRUE)

# The include rule's checker (scripts/check-includes.py, run at configure time) on a small tree.
add_test(NAME IncludeRule.CheckerFailsOnAHeaderOfATargetNotLinked
  COMMAND "${HVCAST_CHECK_PYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/scripts/check_includes_test.py")

# Debian's Prometheus scrapes the server's /metrics (skips, saying why, without prometheus).
add_test(NAME Metrics.PrometheusScrapesTheServer
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/server/prometheus_scrape_test.sh" "${PROJECT_BINARY_DIR}")
set_tests_properties(Metrics.PrometheusScrapesTheServer PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 180)

# deploy/: the container image in podman, replicas behind nginx (spread, classroom affinity, a
# replica's death), the Kubernetes manifests checked and played (tests/deploy/; parts skip, saying
# why, without nginx, buildah or podman).
add_test(NAME Deploy.ImageReplicasAndKubernetes
  COMMAND sh -c "\"$1\" -c '${python_check}' 2>/dev/null || { echo \"SKIP: needs python3-grpcio, python3-protobuf and python3-pytest for $1\"; exit 77; }; exec \"$1\" -m pytest -q -s -p no:cacheprovider \"$2\""
    sh "${HVCAST_PYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/deploy")
set_tests_properties(Deploy.ImageReplicasAndKubernetes PROPERTIES
  ENVIRONMENT "HVCAST_BIN_DIR=${PROJECT_BINARY_DIR}"
  SKIP_RETURN_CODE 77 TIMEOUT 600 RUN_SERIAL TRUE)
