add_executable(tasksync main.cpp)
target_link_libraries(tasksync PRIVATE tasksync::distributed CLI11::CLI11)
