# Two libraries of generated code, so that the layers below the service never link gRPC:
#   hvcast::schema  the scene schema and the series manifest (messages only, libprotobuf): what
#                   core and the offline tools (hvcast-render, hvcast-bench, ...) need;
#   hvcast::proto   the service's messages and gRPC stubs, and gRPC's reflection service, over
#                   the schema: what the server and the thin clients link.
find_program(HVCAST_GRPC_CPP_PLUGIN grpc_cpp_plugin REQUIRED)
set(gen_dir "${CMAKE_CURRENT_BINARY_DIR}/gen")
file(MAKE_DIRECTORY "${gen_dir}")

# Generates C++ for each .proto (with gRPC stubs when WITH_GRPC) and lists the sources in OUT.
function(hvcast_protoc out with_grpc)
  set(sources)
  foreach(proto ${ARGN})
    get_filename_component(stem "${proto}" NAME_WE)
    get_filename_component(rel_dir "${proto}" DIRECTORY)
    set(base "${gen_dir}/${rel_dir}/${stem}")
    set(outputs "${base}.pb.cc" "${base}.pb.h")
    set(grpc_args)
    if(with_grpc)
      list(APPEND outputs "${base}.grpc.pb.cc" "${base}.grpc.pb.h")
      set(grpc_args --grpc_out=${gen_dir} --plugin=protoc-gen-grpc=${HVCAST_GRPC_CPP_PLUGIN})
    endif()
    add_custom_command(
      OUTPUT ${outputs}
      COMMAND protobuf::protoc --proto_path=${CMAKE_CURRENT_SOURCE_DIR} --cpp_out=${gen_dir}
        ${grpc_args} ${CMAKE_CURRENT_SOURCE_DIR}/${proto}
      DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${proto}"
      COMMENT "protoc ${proto}")
    list(APPEND sources "${base}.pb.cc")
    if(with_grpc)
      list(APPEND sources "${base}.grpc.pb.cc")
    endif()
  endforeach()
  set(${out} ${sources} PARENT_SCOPE)
endfunction()

hvcast_protoc(schema_sources OFF hvcast/v1/series.proto hvcast/v1/scene.proto)
add_library(hvcast_schema STATIC ${schema_sources})
add_library(hvcast::schema ALIAS hvcast_schema)
target_include_directories(hvcast_schema PUBLIC "${gen_dir}")
target_link_libraries(hvcast_schema PUBLIC protobuf::libprotobuf)
set_target_properties(hvcast_schema PROPERTIES POSITION_INDEPENDENT_CODE ON)

hvcast_protoc(service_sources ON hvcast/v1/service.proto grpc/reflection/v1/reflection.proto)
add_library(hvcast_proto STATIC ${service_sources})
add_library(hvcast::proto ALIAS hvcast_proto)
target_link_libraries(hvcast_proto PUBLIC hvcast::schema PkgConfig::GRPCPP)
set_target_properties(hvcast_proto PROPERTIES POSITION_INDEPENDENT_CODE ON)
