# End-to-end tests across languages. The Python client uses Debian's python3-grpcio with stubs
# generated here at build time (the API works for design tools that are not C++).
set(FURROW_PY_OUT ${CMAKE_CURRENT_BINARY_DIR}/py)
set(FURROW_PY_PROTOS spec results study_service dataset_service worker_service)
set(FURROW_PY_STUBS)
foreach(p ${FURROW_PY_PROTOS})
  list(APPEND FURROW_PY_STUBS ${FURROW_PY_OUT}/furrow/v1/${p}_pb2.py ${FURROW_PY_OUT}/furrow/v1/${p}_pb2_grpc.py)
endforeach()
list(APPEND FURROW_PY_STUBS ${FURROW_PY_OUT}/grpc/health/v1/health_pb2.py
  ${FURROW_PY_OUT}/grpc/reflection/v1alpha/reflection_pb2.py)
set(FURROW_PY_SOURCES)
foreach(p ${FURROW_PY_PROTOS})
  list(APPEND FURROW_PY_SOURCES ${CMAKE_SOURCE_DIR}/proto/furrow/v1/${p}.proto)
endforeach()
add_custom_command(
  OUTPUT ${FURROW_PY_STUBS}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${FURROW_PY_OUT}
  COMMAND ${Protobuf_PROTOC_EXECUTABLE} -I ${CMAKE_SOURCE_DIR}/proto --python_out=${FURROW_PY_OUT}
          --grpc_out=${FURROW_PY_OUT} --plugin=protoc-gen-grpc=/usr/bin/grpc_python_plugin
          ${FURROW_PY_SOURCES}
  COMMAND ${Protobuf_PROTOC_EXECUTABLE} -I /usr/share/grpc-proto --python_out=${FURROW_PY_OUT}
          --grpc_out=${FURROW_PY_OUT} --plugin=protoc-gen-grpc=/usr/bin/grpc_python_plugin
          /usr/share/grpc-proto/grpc/health/v1/health.proto
          /usr/share/grpc-proto/grpc/reflection/v1alpha/reflection.proto
  DEPENDS ${FURROW_PY_SOURCES}
  COMMENT "Python stubs for the furrow API")
add_custom_target(furrow_python_stubs ALL DEPENDS ${FURROW_PY_STUBS})
add_dependencies(furrow_python_stubs furrow-server furrow-worker)

# /usr/bin/python3 explicitly: the python3 first on PATH may lack Debian's grpc module.
add_test(NAME e2e_python_client
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python_client.py
          --stubs ${FURROW_PY_OUT} --build ${CMAKE_BINARY_DIR})
set_tests_properties(e2e_python_client PROPERTIES LABELS e2e TIMEOUT 120)

# deploy/local/demo end to end on the built tree: 2 gang angles, 2 workers, fidelity from
# FURROW_DEMO_FIDELITY (default test; a cheaper one can be named there). Minutes: label slow.
add_test(NAME e2e_demo COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/demo_test.sh ${CMAKE_SOURCE_DIR}
  ${CMAKE_BINARY_DIR})
set_tests_properties(e2e_demo PROPERTIES LABELS "e2e;slow" TIMEOUT 1200
  ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive")
