cmake_minimum_required(VERSION 3.22)
project(tasksync VERSION 0.1.0 LANGUAGES C CXX)  # C: the idlc-generated DDS type

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
add_compile_options(-Wall -Wextra -Wpedantic)
# GCC 12 reports false -Wrestrict positives inside std::string concatenation (GCC PR 105329).
add_compile_options(-Wno-restrict)

include(CTest)  # defines BUILD_TESTING

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(orocos_kdl REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Protobuf REQUIRED)
find_package(CycloneDDS REQUIRED)
find_package(Threads REQUIRED)

add_subdirectory(proto)
add_subdirectory(plant)
add_subdirectory(netem)
add_subdirectory(agent)

if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  find_package(benchmark REQUIRED)
  add_subdirectory(tests)
endif()
