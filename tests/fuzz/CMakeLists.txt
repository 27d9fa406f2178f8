# libFuzzer targets (docs/reliability.md, "Fuzzing"), in a build of their own configured with
# clang and -DTASKSYNC_FUZZ=ON; tests/fuzz/run_fuzzer.sh makes that build and runs them.
set(TASKSYNC_FUZZ_SCENARIO ${CMAKE_CURRENT_SOURCE_DIR}/receive_scenario.yaml)

# Coverage guidance where the input goes: codec and validators, the receive path (agent node,
# link model, shim, jitter buffer) and the Protobuf parser. The plant and the controller run
# under the sanitizers only: instrumenting their arithmetic took most of the time (perf: 40 % in
# __sanitizer_cov_trace_cmp*) and guides nothing; coverage_ignorelist.txt keeps Eigen out too.
set(coverage -fsanitize=fuzzer-no-link -fsanitize-coverage-ignorelist=${CMAKE_CURRENT_SOURCE_DIR}/coverage_ignorelist.txt)
foreach(target tasksync_wire tasksync_runtime tasksync_netem tasksync_proto)
  target_compile_options(${target} PRIVATE ${coverage})
endforeach()
# The input surfaces' targets (docs/reliability.md, "Hostile input"): the scenario reader and the
# campaign loader whole; of the plant and the coordinator, the one file each that reads the input.
foreach(target tasksync_scenario tasksync_campaign)
  target_compile_options(${target} PRIVATE ${coverage})
endforeach()
set_source_files_properties(${PROJECT_SOURCE_DIR}/plant/src/urdf_chain.cpp DIRECTORY ${PROJECT_SOURCE_DIR}/plant
                            PROPERTIES COMPILE_OPTIONS "${coverage}")
set_source_files_properties(${PROJECT_SOURCE_DIR}/agent/distributed/src/operator_console.cpp
                            DIRECTORY ${PROJECT_SOURCE_DIR}/agent/distributed PROPERTIES COMPILE_OPTIONS "${coverage}")

add_executable(tasksync_receive_fuzzer receive_fuzzer.cpp)
target_link_libraries(tasksync_receive_fuzzer PRIVATE tasksync::wire)
target_compile_options(tasksync_receive_fuzzer PRIVATE ${coverage})
target_link_options(tasksync_receive_fuzzer PRIVATE -fsanitize=fuzzer)
target_compile_definitions(tasksync_receive_fuzzer PRIVATE TASKSYNC_FUZZ_SCENARIO="${TASKSYNC_FUZZ_SCENARIO}")

# Writes the seed corpus: tasksync_fuzz_seeds tests/fuzz/corpus
add_executable(tasksync_fuzz_seeds make_seeds.cpp)
target_link_libraries(tasksync_fuzz_seeds PRIVATE tasksync::wire)
target_compile_definitions(tasksync_fuzz_seeds PRIVATE TASKSYNC_FUZZ_SCENARIO="${TASKSYNC_FUZZ_SCENARIO}")

# One target per input surface; fuzz_files.hpp lays out the shipped files from the source tree.
foreach(surface scenario set urdf campaign operator)
  add_executable(tasksync_${surface}_fuzzer ${surface}_fuzzer.cpp)
  target_compile_options(tasksync_${surface}_fuzzer PRIVATE ${coverage})
  target_link_options(tasksync_${surface}_fuzzer PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(tasksync_${surface}_fuzzer PRIVATE TASKSYNC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
target_link_libraries(tasksync_scenario_fuzzer PRIVATE tasksync::distributed)  # check's security check
target_link_libraries(tasksync_set_fuzzer PRIVATE tasksync::distributed)
target_link_libraries(tasksync_urdf_fuzzer PRIVATE tasksync::plant)
target_link_libraries(tasksync_campaign_fuzzer PRIVATE tasksync::campaign)
target_link_libraries(tasksync_operator_fuzzer PRIVATE tasksync::distributed)

# Writes the scenario target's dictionary: tasksync_scenario_dict FILE deploy/scenarios/*.yaml
add_executable(tasksync_scenario_dict scenario_dict.cpp)
target_link_libraries(tasksync_scenario_dict PRIVATE tasksync::scenario)
