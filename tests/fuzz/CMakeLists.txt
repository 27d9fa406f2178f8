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

add_executable(tasksync_receive_fuzzer receive_fuzzer.cpp)
target_link_libraries(tasksync_receive_fuzzer PRIVATE tasksync::wire)
target_compile_options(tasksync_receive_fuzzer PRIVATE ${coverage})
target_link_options(tasksync_receive_fuzzer PRIVATE -fsanitize=fuzzer)
target_compile_definitions(tasksync_receive_fuzzer PRIVATE TASKSYNC_FUZZ_SCENARIO="${TASKSYNC_FUZZ_SCENARIO}")

# Writes the seed corpus: tasksync_fuzz_seeds tests/fuzz/corpus
add_executable(tasksync_fuzz_seeds make_seeds.cpp)
target_link_libraries(tasksync_fuzz_seeds PRIVATE tasksync::wire)
target_compile_definitions(tasksync_fuzz_seeds PRIVATE TASKSYNC_FUZZ_SCENARIO="${TASKSYNC_FUZZ_SCENARIO}")
