add_library(tasksync_distributed
  src/wire.cpp
  src/process_options.cpp
  src/agent_process.cpp
  src/coordinator.cpp
  src/launcher.cpp
  src/status_server.cpp)
add_library(tasksync::distributed ALIAS tasksync_distributed)
target_include_directories(tasksync_distributed PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tasksync_distributed
  PUBLIC tasksync::runtime tasksync::transport tasksync::proto
  PRIVATE Boost::headers Threads::Threads)
