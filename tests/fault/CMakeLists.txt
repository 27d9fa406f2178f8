# Fault tests (docs/reliability.md, tests/fault/fault_test.py): real processes over Cyclone DDS
# on loopback, each bounded in time and printing its figures. `ctest -L fault`. Serial: the
# real-time ones run nine 1 kHz processes on machines with few cores.
foreach(case kill-restart virtual-kill coordinator-restart partition split-ring loss-sweep)
  add_test(NAME fault.${case} COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/fault_test.py ${case} $<TARGET_FILE:tasksync>)
  set_tests_properties(fault.${case} PROPERTIES LABELS fault TIMEOUT 300 RUN_SERIAL TRUE)
endforeach()
add_test(NAME fault.rogue
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/fault_test.py rogue $<TARGET_FILE:tasksync> $<TARGET_FILE:tasksync_rogue>)
set_tests_properties(fault.rogue PROPERTIES LABELS fault TIMEOUT 300 RUN_SERIAL TRUE)
