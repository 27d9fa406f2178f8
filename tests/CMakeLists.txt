include(GoogleTest)

# One GoogleTest executable per source folder, mirroring the source tree.
function(tasksync_test name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE tasksync::runtime GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    TASKSYNC_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios"
    TASKSYNC_BIN="$<TARGET_FILE:tasksync>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

tasksync_test(plant_tests
  plant/planar_arm_test.cpp
  plant/omni_test.cpp
  plant/arm_plant_test.cpp
  plant/simulated_arm_test.cpp)
tasksync_test(netem_tests
  netem/delay_model_test.cpp
  netem/sample_history_test.cpp
  netem/delay_statistics_test.cpp
  netem/link_model_test.cpp
  netem/jitter_buffer_test.cpp)
tasksync_test(control_tests
  control/regressor_test.cpp
  control/task_space_controller_test.cpp
  control/sync_law_test.cpp
  control/graph_test.cpp)
tasksync_test(runtime_tests
  runtime/scenario_test.cpp
  runtime/link_health_test.cpp
  runtime/agent_node_test.cpp
  runtime/simulator_test.cpp
  runtime/paper_claims_test.cpp
  runtime/omni_experiment_test.cpp
  runtime/cli_test.cpp)
add_dependencies(runtime_tests tasksync)
tasksync_test(transport_tests transport/transport_test.cpp)
target_link_libraries(transport_tests PRIVATE tasksync::transport)
# The other end of the tests where a reliable writer runs out of room.
add_executable(transport_stalled_reader transport/stalled_reader.cpp)
target_link_libraries(transport_stalled_reader PRIVATE tasksync::transport)
target_compile_definitions(transport_tests PRIVATE TASKSYNC_STALLED_READER_BIN="$<TARGET_FILE:transport_stalled_reader>")
add_dependencies(transport_tests transport_stalled_reader)
tasksync_test(distributed_tests
  distributed/wire_test.cpp
  distributed/input_validator_test.cpp
  distributed/clock_sync_test.cpp
  distributed/integration_test.cpp)
target_link_libraries(distributed_tests PRIVATE tasksync::distributed)
add_dependencies(distributed_tests tasksync)
# Its own binary: it replaces the global allocator to count allocations.
tasksync_test(allocation_tests runtime/allocation_test.cpp)
target_link_libraries(allocation_tests PRIVATE tasksync::wire)

# The libFuzzer target under ASan + UBSan, in a clang build of its own next to this one, for at
# least 10^5 inputs (tests/fuzz/run_fuzzer.sh, docs/reliability.md). Serial: it compiles with
# both cores, and the real-time tests must not share them.
add_test(NAME fuzz.receive_path COMMAND ${PROJECT_SOURCE_DIR}/tests/fuzz/run_fuzzer.sh ${CMAKE_BINARY_DIR}/fuzz)
set_tests_properties(fuzz.receive_path PROPERTIES LABELS fuzz RUN_SERIAL TRUE TIMEOUT 3000)

add_subdirectory(bench)
add_subdirectory(netns)
add_subdirectory(docker)
add_subdirectory(security)
add_subdirectory(fault)
