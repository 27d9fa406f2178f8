# The container deployment end to end (deploy/docker/test-compose.sh): the images, compose files
# written by deploy/docker/compose.py from the scenario, the Omni experiment (3 agents) on host
# networking and eight arms on a ring (8 agents) on a bridge network under docker-compose,
# summary.json against the convergence criteria, the virtual-clock run against `tasksync sim`.
# As root only (else skipped); minutes, since the image build compiles tasksync once more:
# `ctest -LE docker` leaves it out.
add_test(NAME docker_compose
  COMMAND ${PROJECT_SOURCE_DIR}/deploy/docker/test-compose.sh ${CMAKE_CURRENT_BINARY_DIR}/out)
# RUN_SERIAL: on 2 cores the image build and the 1 kHz agents would disturb, and be disturbed by,
# the other real-time tests.
set_tests_properties(docker_compose PROPERTIES
  LABELS docker TIMEOUT 3600 RUN_SERIAL TRUE SKIP_RETURN_CODE 77)
