add_library(tasksync_netem
  src/delay_model.cpp
  src/delay_statistics.cpp
  src/link_model.cpp
  src/jitter_buffer.cpp)
add_library(tasksync::netem ALIAS tasksync_netem)
target_include_directories(tasksync_netem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
