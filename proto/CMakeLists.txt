# Wire schema: Protobuf messages, and the DDS envelope type that carries their bytes.
# Generated code goes to the build tree, never to the sources.
protobuf_generate_cpp(WIRE_SRCS WIRE_HDRS tasksync.proto)
add_library(tasksync_proto ${WIRE_SRCS} ${WIRE_HDRS})
add_library(tasksync::proto ALIAS tasksync_proto)
target_include_directories(tasksync_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(tasksync_proto PUBLIC protobuf::libprotobuf)

idlc_generate(TARGET tasksync_envelope FILES envelope.idl DEFAULT_EXTENSIBILITY final)
