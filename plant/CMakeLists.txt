add_library(tasksync_plant
  src/planar_arm.cpp
  src/omni.cpp
  src/simulated_arm.cpp
  src/arm_plant.cpp
  src/kdl_reference.cpp)
add_library(tasksync::plant ALIAS tasksync_plant)
target_include_directories(tasksync_plant PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(tasksync_plant SYSTEM PUBLIC ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(tasksync_plant PUBLIC Eigen3::Eigen Boost::headers ${orocos_kdl_LIBRARIES})
