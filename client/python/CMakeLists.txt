# BUILD/python/hvcast: the package as the tests import it (build_stubs.py copies the package's
# modules and generates hvcast/v1 from proto/). Debian's Python is preferred: its python3-grpcio
# and python3-protobuf are where the package's imports look.
find_program(HVCAST_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(HVCAST_PYTHON NAMES python3)
find_program(HVCAST_GRPC_PYTHON_PLUGIN grpc_python_plugin)
file(GLOB hvcast_python_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/hvcast/*.py")
file(GLOB hvcast_protos CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/proto/hvcast/v1/*.proto")
if(HVCAST_PYTHON AND HVCAST_GRPC_PYTHON_PLUGIN)
  set(stamp "${PROJECT_BINARY_DIR}/python/hvcast/.built")
  add_custom_command(
    OUTPUT "${stamp}"
    COMMAND "${HVCAST_PYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/build_stubs.py"
      --out "${PROJECT_BINARY_DIR}/python" --proto "${PROJECT_SOURCE_DIR}/proto"
    COMMAND "${CMAKE_COMMAND}" -E touch "${stamp}"
    DEPENDS ${hvcast_python_sources} ${hvcast_protos} "${CMAKE_CURRENT_SOURCE_DIR}/build_stubs.py"
    COMMENT "the Python package with its generated gRPC modules"
    VERBATIM)
  add_custom_target(hvcast_python ALL DEPENDS "${stamp}")
else()
  message(STATUS "hvcast: no python3 or grpc_python_plugin; the Python package is not built")
endif()
