# Scale (tests/scale/scale_test.py): 64 agent processes and the coordinator over Cyclone DDS on
# loopback, virtual clock, equal to sim. `ctest -L scale`. Serial: 65 processes take both cores
# of a small machine, which would make the real-time tests miss their deadlines.
add_test(NAME scale.ring64 COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/scale_test.py $<TARGET_FILE:tasksync> 64)
set_tests_properties(scale.ring64 PROPERTIES LABELS scale TIMEOUT 600 RUN_SERIAL TRUE)
# N = 128 does not start yet on a 2-core host: after 60 s about half the agents are READY
# (docs/transport.md, Many processes on one host); run it by hand: scale_test.py TASKSYNC 128.
