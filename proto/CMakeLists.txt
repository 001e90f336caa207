# hvcast::proto: the generated messages and gRPC stubs that every layer links.
set(HVCAST_PROTOS
  hvcast/v1/series.proto
  hvcast/v1/scene.proto
  hvcast/v1/service.proto
  grpc/reflection/v1/reflection.proto
)

find_program(HVCAST_GRPC_CPP_PLUGIN grpc_cpp_plugin REQUIRED)
set(gen_dir "${CMAKE_CURRENT_BINARY_DIR}/gen")
file(MAKE_DIRECTORY "${gen_dir}")

set(gen_sources)
foreach(proto ${HVCAST_PROTOS})
  get_filename_component(stem "${proto}" NAME_WE)
  get_filename_component(rel_dir "${proto}" DIRECTORY)
  set(out "${gen_dir}/${rel_dir}/${stem}")
  add_custom_command(
    OUTPUT "${out}.pb.cc" "${out}.pb.h" "${out}.grpc.pb.cc" "${out}.grpc.pb.h"
    COMMAND protobuf::protoc
      --proto_path=${CMAKE_CURRENT_SOURCE_DIR}
      --cpp_out=${gen_dir}
      --grpc_out=${gen_dir}
      --plugin=protoc-gen-grpc=${HVCAST_GRPC_CPP_PLUGIN}
      ${CMAKE_CURRENT_SOURCE_DIR}/${proto}
    DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${proto}"
    COMMENT "protoc ${proto}")
  list(APPEND gen_sources "${out}.pb.cc" "${out}.grpc.pb.cc")
endforeach()

add_library(hvcast_proto STATIC ${gen_sources})
add_library(hvcast::proto ALIAS hvcast_proto)
target_include_directories(hvcast_proto PUBLIC "${gen_dir}")
target_link_libraries(hvcast_proto PUBLIC protobuf::libprotobuf PkgConfig::GRPCPP)
set_target_properties(hvcast_proto PROPERTIES POSITION_INDEPENDENT_CODE ON)
