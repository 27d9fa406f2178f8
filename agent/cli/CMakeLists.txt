add_executable(tasksync main.cpp)
target_link_libraries(tasksync PRIVATE tasksync::runtime CLI11::CLI11)
