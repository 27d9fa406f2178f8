# DDS Security (docs/security.md): real processes over Cyclone DDS on loopback, secured with
# material from deploy/security/generate.sh. `ctest -L security`.

# The outsider the tests set on a secured run.
add_executable(tasksync_rogue rogue.cpp)
target_link_libraries(tasksync_rogue PRIVATE tasksync::distributed CLI11::CLI11)

add_executable(security_tests security_test.cpp)
target_include_directories(security_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(security_tests PRIVATE tasksync::runtime GTest::gtest_main)
target_compile_definitions(security_tests PRIVATE
  TASKSYNC_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios"
  TASKSYNC_BIN="$<TARGET_FILE:tasksync>"
  TASKSYNC_ROGUE_BIN="$<TARGET_FILE:tasksync_rogue>"
  TASKSYNC_SECURITY_GENERATE="${PROJECT_SOURCE_DIR}/deploy/security/generate.sh")
add_dependencies(security_tests tasksync tasksync_rogue)
gtest_discover_tests(security_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS security TIMEOUT 120)
