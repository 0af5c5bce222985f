# libFuzzer targets of bad input, a separate CMake project built with clang by scripts/fuzz (not
# part of the catkin build): the ROS-free core and the message checks of src/ros, instrumented
# with -fsanitize=fuzzer-no-link,address,undefined, and one executable per fuzz_*.cpp.
cmake_minimum_required(VERSION 3.16)
project(sca_fuzz CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "the fuzz targets need clang (libFuzzer): cmake -DCMAKE_CXX_COMPILER=clang++")
endif()
get_filename_component(SCA_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)

find_package(Eigen3 REQUIRED)
find_package(fcl REQUIRED)
find_package(octomap REQUIRED)
find_package(urdfdom REQUIRED)
find_package(urdfdom_headers REQUIRED)
find_package(yaml-cpp REQUIRED)

set(SCA_FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
add_compile_options(-g -O1 ${SCA_FUZZ_FLAGS} -fsanitize=fuzzer-no-link)

# The algorithms and the simulation (fuzz_robot_yaml builds the simulator from an accepted config).
file(GLOB SCA_CORE_SOURCES CONFIGURE_DEPENDS ${SCA_ROOT}/src/algorithms/*.cpp ${SCA_ROOT}/src/simulation/*.cpp)
# The message adapters read this package's generated message headers: the devel space of the
# catkin build (scripts/fuzz runs after scripts/build and passes it).
if(NOT SCA_MSG_INCLUDE_DIR OR NOT EXISTS ${SCA_MSG_INCLUDE_DIR}/self_collision_avoidance/SelfDistance.h)
  message(FATAL_ERROR "SCA_MSG_INCLUDE_DIR: the generated message headers (devel/include of the catkin build)")
endif()
add_library(sca_fuzz_core STATIC ${SCA_CORE_SOURCES} ${SCA_ROOT}/src/ros/message_checks.cpp
  ${SCA_ROOT}/src/ros/conversions.cpp ${SCA_ROOT}/src/ros/self_distance_conversions.cpp)
target_include_directories(sca_fuzz_core PUBLIC ${SCA_ROOT}/include ${SCA_MSG_INCLUDE_DIR})
# Debian's ROS 1 headers (sensor_msgs, geometry_msgs, ros/time.h) live in /usr/include.
target_include_directories(sca_fuzz_core SYSTEM PUBLIC ${EIGEN3_INCLUDE_DIRS} ${urdfdom_INCLUDE_DIRS}
  ${urdfdom_headers_INCLUDE_DIRS} ${YAML_CPP_INCLUDE_DIR} ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(sca_fuzz_core PUBLIC fcl ${OCTOMAP_LIBRARIES} ${urdfdom_LIBRARIES} yaml-cpp rostime cpp_common roscpp_serialization)
target_compile_definitions(sca_fuzz_core PUBLIC SCA_SOURCE_DIR="${SCA_ROOT}")

file(GLOB SCA_FUZZ_TARGETS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(source ${SCA_FUZZ_TARGETS})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} sca_fuzz_core)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer ${SCA_FUZZ_FLAGS})
endforeach()
