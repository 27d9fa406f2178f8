# The transport boundary: DDS (the only place that includes Cyclone headers) and in-memory.
file(READ ${PROJECT_SOURCE_DIR}/deploy/cyclonedds/loopback.xml TASKSYNC_LOOPBACK_XML)
configure_file(loopback_config.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/loopback_config.hpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/deploy/cyclonedds/loopback.xml)

add_library(tasksync_transport
  src/dds_transport.cpp
  src/memory_transport.cpp)
add_library(tasksync::transport ALIAS tasksync_transport)
target_include_directories(tasksync_transport
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(tasksync_transport PRIVATE tasksync_envelope CycloneDDS::ddsc)
