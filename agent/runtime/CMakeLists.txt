add_library(tasksync_runtime
  src/agent_core.cpp
  src/run_metrics.cpp
  src/reject_counts.cpp
  src/link_health.cpp
  src/step_bounds.cpp
  src/incoming_link.cpp
  src/agent_node.cpp
  src/live_scene.cpp
  src/operator_input.cpp
  src/reference_relay.cpp
  src/run_recorder.cpp
  src/timeseries_writer.cpp
  src/simulator.cpp)
add_library(tasksync::runtime ALIAS tasksync_runtime)
target_include_directories(tasksync_runtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tasksync_runtime
  PUBLIC tasksync::scenario nlohmann_json::nlohmann_json)
