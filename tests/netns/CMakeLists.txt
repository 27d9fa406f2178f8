# Across network namespaces joined by a bridge (deploy/netns/lan.sh): real processes, real
# sockets, real link impairments. Root only: they skip (77) elsewhere. Serial: each runs five
# 1 kHz processes for 20 s (fleet: 33 processes on the virtual clock), on machines with few cores.
foreach(case paper partition discovery fleet)
  add_test(NAME netns.${case}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/netns_test.sh ${case} $<TARGET_FILE:tasksync>)
  set_tests_properties(netns.${case} PROPERTIES
    LABELS netns SKIP_RETURN_CODE 77 TIMEOUT 240 RUN_SERIAL TRUE)
endforeach()
