# Generated protobuf and gRPC code for the public contract, in its own library so that the
# project's strict warnings never apply to it.
set(FURROW_PROTOS
  ${CMAKE_CURRENT_SOURCE_DIR}/furrow/v1/spec.proto
  ${CMAKE_CURRENT_SOURCE_DIR}/furrow/v1/results.proto
  ${CMAKE_CURRENT_SOURCE_DIR}/furrow/v1/study_service.proto
  ${CMAKE_CURRENT_SOURCE_DIR}/furrow/v1/dataset_service.proto
  ${CMAKE_CURRENT_SOURCE_DIR}/furrow/v1/worker_service.proto)

add_library(furrow_proto STATIC ${FURROW_PROTOS})
set(FURROW_PROTO_OUT ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${FURROW_PROTO_OUT})
protobuf_generate(TARGET furrow_proto LANGUAGE cpp
  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
  PROTOC_OUT_DIR ${FURROW_PROTO_OUT})
protobuf_generate(TARGET furrow_proto LANGUAGE grpc
  GENERATE_EXTENSIONS .grpc.pb.h .grpc.pb.cc
  PLUGIN "protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>"
  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
  PROTOC_OUT_DIR ${FURROW_PROTO_OUT})
target_include_directories(furrow_proto PUBLIC ${FURROW_PROTO_OUT})
target_link_libraries(furrow_proto PUBLIC protobuf::libprotobuf gRPC::grpc++ gRPC::grpc++_reflection)
target_compile_options(furrow_proto PRIVATE -w)
