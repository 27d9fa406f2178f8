# The container deployment end to end (deploy/docker/test-compose.sh): the images, the paper's
# delay scenario under docker-compose on host and bridge networks, summary.json against the
# convergence criteria. As root only (else skipped); minutes, since the image build compiles
# tasksync once more: `ctest -LE docker` leaves it out.
add_test(NAME docker_compose
  COMMAND ${PROJECT_SOURCE_DIR}/deploy/docker/test-compose.sh ${CMAKE_CURRENT_BINARY_DIR}/out)
# RUN_SERIAL: on 2 cores the image build and the 1 kHz agents would disturb, and be disturbed by,
# the other real-time tests.
set_tests_properties(docker_compose PROPERTIES
  LABELS docker TIMEOUT 3600 RUN_SERIAL TRUE SKIP_RETURN_CODE 77)
