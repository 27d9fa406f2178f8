include(GoogleTest)

# One GoogleTest executable per source folder, mirroring the source tree. RUNTIME names the
# runtime library to link (default tasksync::runtime).
function(tasksync_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "RUNTIME" "")
  if(NOT arg_RUNTIME)
    set(arg_RUNTIME tasksync::runtime)
  endif()
  add_executable(${name} ${arg_UNPARSED_ARGUMENTS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${arg_RUNTIME} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    TASKSYNC_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios"
    TASKSYNC_BIN="$<TARGET_FILE:tasksync>"
    TASKSYNC_ROBOT_DIR="${PROJECT_SOURCE_DIR}/deploy/robots"
    TASKSYNC_TEST_URDF_DIR="${CMAKE_CURRENT_SOURCE_DIR}/plant/urdf")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

tasksync_test(plant_tests
  plant/planar_arm_test.cpp
  plant/omni_test.cpp
  plant/arm_plant_test.cpp
  plant/simulated_arm_test.cpp
  plant/urdf_arm_test.cpp)
tasksync_test(netem_tests
  netem/delay_model_test.cpp
  netem/sample_history_test.cpp
  netem/delay_statistics_test.cpp
  netem/link_model_test.cpp
  netem/shim_test.cpp
  netem/jitter_buffer_test.cpp)
tasksync_test(control_tests
  control/regressor_test.cpp
  control/serial_chain_regressor_test.cpp
  control/task_space_controller_test.cpp
  control/subtask_test.cpp
  control/trajectory_test.cpp
  control/sync_law_test.cpp
  control/graph_test.cpp)
# agent/scenario: reading scenario files, their expansion and provenance; a table of bad inputs.
tasksync_test(scenario_tests
  scenario/config_node_test.cpp
  scenario/scenario_test.cpp
  scenario/bad_input_test.cpp
  scenario/provenance_test.cpp)
tasksync_test(runtime_tests
  runtime/run_metrics_test.cpp
  runtime/link_health_test.cpp
  runtime/agent_node_test.cpp
  runtime/operator_input_test.cpp
  runtime/reference_relay_test.cpp
  runtime/step_bounds_test.cpp
  runtime/simulator_test.cpp
  runtime/paper_claims_test.cpp
  runtime/urdf_fleet_test.cpp
  runtime/omni_experiment_test.cpp)
add_dependencies(runtime_tests tasksync)
# agent/cli: the tasksync binary as a user runs it.
tasksync_test(cli_tests cli/cli_test.cpp)
add_dependencies(cli_tests tasksync)
# agent/campaign: campaign files and the database, and `tasksync sweep` as real processes.
tasksync_test(campaign_tests campaign/campaign_test.cpp campaign/sweep_test.cpp RUNTIME tasksync::campaign)
target_link_libraries(campaign_tests PRIVATE SQLite::SQLite3)
add_dependencies(campaign_tests tasksync)
# agent/campaign's Slurm executor without a cluster; on one: tests/slurm (ctest -L slurm).
tasksync_test(slurm_executor_tests slurm/slurm_executor_test.cpp RUNTIME tasksync::campaign)
# agent/transport: the DDS boundary and the in-memory bus.
tasksync_test(transport_tests transport/transport_test.cpp)
target_link_libraries(transport_tests PRIVATE tasksync::transport)
# The other end of the tests where a reliable writer runs out of room.
add_executable(transport_stalled_reader transport/stalled_reader.cpp)
target_link_libraries(transport_stalled_reader PRIVATE tasksync::transport)
target_compile_definitions(transport_tests PRIVATE TASKSYNC_STALLED_READER_BIN="$<TARGET_FILE:transport_stalled_reader>")
add_dependencies(transport_tests transport_stalled_reader)
tasksync_test(distributed_tests
  distributed/wire_test.cpp
  distributed/operator_console_test.cpp
  distributed/agent_process_test.cpp
  distributed/input_validator_test.cpp
  distributed/clock_sync_test.cpp
  distributed/step_aligner_test.cpp
  distributed/live_graph_test.cpp
  distributed/run_summary_test.cpp
  distributed/coordinator_test.cpp
  distributed/live_stream_test.cpp
  distributed/integration_test.cpp)
target_link_libraries(distributed_tests PRIVATE tasksync::distributed Boost::headers)
add_dependencies(distributed_tests tasksync)
# The ROS 2 mirror read by a plain Cyclone reader of the rosidl-shaped type (docs/ros2.md).
tasksync_test(ros2_mirror_tests distributed/ros2_mirror_test.cpp)
target_link_libraries(ros2_mirror_tests PRIVATE tasksync::transport tasksync_ros2_msgs CycloneDDS::ddsc)
add_dependencies(ros2_mirror_tests tasksync)
# A second build of a library, `<target>_checked`: the same sources with Eigen's run-time
# allocation check (EIGEN_RUNTIME_NO_MALLOC) and with assertions on, since Release's NDEBUG would
# turn the eigen_assert that reports a forbidden allocation into nothing. Its tasksync
# dependencies are the checked builds made before it. Only the allocation test links these: in one
# binary with the normal libraries, Eigen's inline code would exist in two versions.
function(tasksync_checked_copy original)
  get_target_property(dir ${original} SOURCE_DIR)
  get_target_property(sources ${original} SOURCES)
  get_target_property(includes ${original} INCLUDE_DIRECTORIES)
  get_target_property(libraries ${original} LINK_LIBRARIES)
  list(TRANSFORM sources PREPEND ${dir}/)
  set(checked_libraries "")
  if(NOT libraries)
    set(libraries "")
  endif()
  foreach(library ${libraries})
    if(TARGET ${library})
      get_target_property(aliased ${library} ALIASED_TARGET)
      if(aliased AND TARGET ${aliased}_checked)
        set(library ${aliased}_checked)
      endif()
    endif()
    list(APPEND checked_libraries ${library})
  endforeach()
  add_library(${original}_checked STATIC ${sources})
  target_include_directories(${original}_checked PUBLIC ${includes})
  target_link_libraries(${original}_checked PUBLIC ${checked_libraries})
  target_compile_definitions(${original}_checked PUBLIC EIGEN_RUNTIME_NO_MALLOC)
  target_compile_options(${original}_checked PUBLIC -UNDEBUG)
endfunction()
foreach(library tasksync_plant tasksync_netem tasksync_control tasksync_scenario tasksync_runtime tasksync_wire)
  tasksync_checked_copy(${library})
endforeach()
# Its own binary: it replaces the C allocator to count allocations, and runs the step on the
# checked libraries.
tasksync_test(allocation_tests runtime/allocation_test.cpp RUNTIME tasksync_wire_checked)
target_link_libraries(allocation_tests PRIVATE tasksync::transport)

# The libFuzzer targets under ASan + UBSan, in one clang build of their own next to this one,
# each for its CI count of inputs (tests/fuzz/run_fuzzer.sh, docs/reliability.md). Serial: the
# first compiles with both cores, and the real-time tests must not share them; the others find
# the build made.
add_test(NAME fuzz.receive_path COMMAND ${PROJECT_SOURCE_DIR}/tests/fuzz/run_fuzzer.sh ${CMAKE_BINARY_DIR}/fuzz)
set_tests_properties(fuzz.receive_path PROPERTIES LABELS fuzz RUN_SERIAL TRUE TIMEOUT 3000)
foreach(surface scenario set urdf campaign operator)
  add_test(NAME fuzz.${surface} COMMAND ${PROJECT_SOURCE_DIR}/tests/fuzz/run_fuzzer.sh ${CMAKE_BINARY_DIR}/fuzz)
  set_tests_properties(fuzz.${surface} PROPERTIES LABELS fuzz RUN_SERIAL TRUE TIMEOUT 3000 ENVIRONMENT TARGET=${surface})
endforeach()
# The fuzz targets' findings (tests/fuzz/regressions), replayed through the same entry points in
# this build, in every CI run.
tasksync_test(fuzz_regression_tests fuzz/regression_test.cpp RUNTIME tasksync::campaign)
target_link_libraries(fuzz_regression_tests PRIVATE tasksync::distributed)
target_compile_definitions(fuzz_regression_tests PRIVATE TASKSYNC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_subdirectory(bench)
add_subdirectory(netns)
add_subdirectory(docker)
add_subdirectory(security)
add_subdirectory(fault)
add_subdirectory(scale)
add_subdirectory(package)
add_subdirectory(browser)
add_subdirectory(slurm)
