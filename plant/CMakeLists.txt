add_library(tasksync_plant
  src/planar_arm.cpp
  src/omni.cpp
  src/simulated_arm.cpp
  src/arm_plant.cpp
  src/kdl_reference.cpp
  src/serial_chain.cpp
  src/urdf_chain.cpp
  src/urdf_arm.cpp)
add_library(tasksync::plant ALIAS tasksync_plant)
target_include_directories(tasksync_plant PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(tasksync_plant SYSTEM PUBLIC ${orocos_kdl_INCLUDE_DIRS})
# urdfdom and kdl_parser stay behind src/urdf_chain.cpp (STYLE 5).
target_include_directories(tasksync_plant SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS} ${KDL_PARSER_INCLUDE_DIR})
target_link_libraries(tasksync_plant PUBLIC Eigen3::Eigen Boost::headers ${orocos_kdl_LIBRARIES})
# tasksync::log: urdfdom's console_bridge messages pass into the one log format.
target_link_libraries(tasksync_plant PRIVATE tasksync::log ${urdfdom_LIBRARIES} ${KDL_PARSER_LIBRARY})
