add_executable(tasksync main.cpp)
target_link_libraries(tasksync PRIVATE tasksync::distributed CLI11::CLI11)
# `tasksync report` runs the plotting script from the source tree unless TASKSYNC_REPORT_SCRIPT says otherwise.
target_compile_definitions(tasksync PRIVATE
  TASKSYNC_REPORT_SCRIPT="${PROJECT_SOURCE_DIR}/agent/report/tasksync_report.py")
