# One file per subcommand (or per group sharing options), registered by main (command.hpp).
add_executable(tasksync main.cpp check.cpp sim.cpp distributed_commands.cpp report.cpp sweep.cpp introspection.cpp
  help.cpp summary_print.cpp)
target_link_libraries(tasksync PRIVATE tasksync::distributed tasksync::campaign CLI11::CLI11)
install(TARGETS tasksync RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# `tasksync report` and `sweep-report` run the plotting scripts installed beside the binary
# (../share/tasksync); a binary still in this build directory runs the source tree's instead.
# TASKSYNC_REPORT_SCRIPT / TASKSYNC_SWEEP_REPORT_SCRIPT override both.
target_compile_definitions(tasksync PRIVATE
  TASKSYNC_BUILD_DIR="${CMAKE_CURRENT_BINARY_DIR}"
  TASKSYNC_SOURCE_REPORT_DIR="${PROJECT_SOURCE_DIR}/agent/report"
  TASKSYNC_INSTALLED_REPORT_DIR="${CMAKE_INSTALL_DATADIR}/tasksync")
