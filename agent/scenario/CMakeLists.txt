# Scenario files (docs/scenarios.md): strict YAML reading, the declared keys of each block, fleet
# and topology expansion, the plant specs, the canonical resolved scenario and its SHA-256. Below
# the runtime: it knows the models a scenario names, not how agents step.
add_library(tasksync_scenario
  src/config_node.cpp
  src/scenario.cpp
  src/scenario_expansion.cpp
  src/plant_spec.cpp
  src/operator_spec.cpp
  src/failure_policy.cpp
  src/provenance.cpp)
add_library(tasksync::scenario ALIAS tasksync_scenario)
target_include_directories(tasksync_scenario PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tasksync_scenario
  PUBLIC tasksync::control tasksync::netem tasksync::version yaml-cpp
  PRIVATE OpenSSL::Crypto)
