cmake_minimum_required(VERSION 3.16)
project(self_collision_avoidance)

# Builds as a catkin package: with catkin_make over a workspace (scripts/build), or alone with
#   cmake -S . -B build/plain && cmake --build build/plain
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
add_compile_options(-Wall -Wextra)

option(SCA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(SCA_SANITIZE)
  # -O1 and line tables only (-g1), after the build type's flags so they win: the sanitizers'
  # recommended optimisation level and enough for symbolised reports; meant to shorten the
  # instrumented build, which scripts/sanitize does from scratch in CI.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -O1 -g1)
  add_link_options(-fsanitize=address,undefined)
endif()

set(SCA_CATKIN_COMPONENTS
  roscpp nodelet pluginlib std_msgs std_srvs sensor_msgs geometry_msgs visualization_msgs
  tf2 tf2_ros tf2_eigen tf2_geometry_msgs diagnostic_updater dynamic_reconfigure
  interactive_markers message_generation shape_msgs)
find_package(catkin REQUIRED COMPONENTS ${SCA_CATKIN_COMPONENTS})
find_package(Eigen3 REQUIRED)
find_package(fcl REQUIRED)
find_package(octomap REQUIRED)
find_package(urdfdom REQUIRED)
find_package(urdfdom_headers REQUIRED)
find_package(yaml-cpp REQUIRED)

# Messages and services: every file in msg/ and srv/.
add_message_files(DIRECTORY msg)
add_service_files(DIRECTORY srv)
generate_messages(DEPENDENCIES std_msgs sensor_msgs geometry_msgs shape_msgs)

# Run-time reconfiguration: every cfg/*.cfg.
file(GLOB SCA_CFG_FILES RELATIVE ${PROJECT_SOURCE_DIR} CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/cfg/*.cfg)
if(SCA_CFG_FILES)
  generate_dynamic_reconfigure_options(${SCA_CFG_FILES})
endif()

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES sca_algorithms sca_simulation sca_experiments sca_fitting sca_ros sca_nodelets
  CATKIN_DEPENDS roscpp nodelet std_msgs sensor_msgs geometry_msgs shape_msgs visualization_msgs message_runtime
  DEPENDS EIGEN3)

# ---------------------------------------------------------------------------------------------
# ROS-free libraries, one per concern (src/FOLDER/*.cpp, headers in include/.../FOLDER/ except
# the algorithms', which are the package's top-level headers). They depend on Eigen, FCL,
# urdfdom and yaml-cpp only.
function(sca_library name folder)
  file(GLOB sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${folder}/*.cpp)
  add_library(${name} ${sources})
  target_include_directories(${name} PUBLIC include)
  target_link_libraries(${name} PUBLIC ${ARGN})
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()
# The paper's algorithms: kinematics, capsule model, self distance, avoidance, motion control,
# and the pipeline's input checks and hold decisions.
sca_library(sca_algorithms algorithms fcl ${OCTOMAP_LIBRARIES} ${urdfdom_LIBRARIES} yaml-cpp)
target_include_directories(sca_algorithms SYSTEM PUBLIC ${EIGEN3_INCLUDE_DIRS} ${OCTOMAP_INCLUDE_DIRS} ${urdfdom_INCLUDE_DIRS}
  ${urdfdom_headers_INCLUDE_DIRS} ${YAML_CPP_INCLUDE_DIR})
# The kinematic simulation: the simulator and the closed loop of the cores.
sca_library(sca_simulation simulation sca_algorithms)
# The experiment and its measurements: target runs, the experiment's set-up, cases, results and
# core mode (the closed loop of the simulation), latency statistics.
sca_library(sca_experiments experiment sca_simulation sca_algorithms)
# The offline capsule fitting.
sca_library(sca_fitting fitting sca_algorithms)

# ---------------------------------------------------------------------------------------------
# The ROS adapters (src/ros: conversions, message checks, markers, the robot loader) and the
# nodelets over them. The production pipeline (sca_nodelets) links only the algorithms and the
# adapters; the simulator and the benchmark probe have libraries of their own
# (nodelet_plugins.xml).
file(GLOB SCA_ROS_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/ros/*.cpp)
add_library(sca_ros ${SCA_ROS_SOURCES})
target_include_directories(sca_ros SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(sca_ros PUBLIC sca_algorithms ${catkin_LIBRARIES})
add_dependencies(sca_ros ${PROJECT_NAME}_generate_messages_cpp)
if(SCA_CFG_FILES)
  add_dependencies(sca_ros ${PROJECT_NAME}_gencfg)
endif()
add_library(sca_nodelets src/nodelets/self_distance_nodelet.cpp src/nodelets/collision_avoidance_nodelet.cpp
  src/nodelets/motion_control_nodelet.cpp)
target_link_libraries(sca_nodelets PUBLIC sca_ros)
add_library(sca_sim_nodelets src/nodelets/kinematic_sim_nodelet.cpp)
target_link_libraries(sca_sim_nodelets PUBLIC sca_ros sca_simulation)
file(GLOB SCA_BENCHMARK_LIBRARY_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/benchmark/*.cpp)
add_library(sca_benchmark ${SCA_BENCHMARK_LIBRARY_SOURCES})
target_link_libraries(sca_benchmark PUBLIC sca_ros sca_experiments)

# Command-line tools: one executable per src/tools/*.cpp (rosrun self_collision_avoidance NAME).
file(GLOB SCA_TOOL_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/tools/*.cpp)
foreach(tool_source ${SCA_TOOL_SOURCES})
  get_filename_component(tool ${tool_source} NAME_WE)
  # A tool's own further sources, if any: src/tools/NAME/*.cpp.
  file(GLOB tool_parts CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/tools/${tool}/*.cpp)
  add_executable(${tool} ${tool_source} ${tool_parts})
  target_link_libraries(${tool} sca_ros sca_simulation sca_experiments)
  if(tool STREQUAL "fit_capsules")
    # Mesh files (STL, COLLADA, OBJ) through assimp; package:// through roslib.
    target_link_libraries(${tool} sca_fitting assimp roslib)
  endif()
  install(TARGETS ${tool} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endforeach()

install(TARGETS sca_algorithms sca_simulation sca_experiments sca_fitting sca_ros sca_nodelets
  sca_sim_nodelets sca_benchmark
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_GLOBAL_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY launch config urdf rviz DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
# Of scripts/, only the user tools (rosrun): the rest builds, tests and measures a checkout.
install(PROGRAMS scripts/plot_bag scripts/publish_obstacles scripts/random_targets scripts/check_model
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# The manager's launch prefix, where manager.launch finds it: $(find PKG)/scripts.
install(PROGRAMS scripts/realtime_exec DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/scripts)

# ---------------------------------------------------------------------------------------------
# Benchmarks: one Google Benchmark binary (rosrun self_collision_avoidance sca_benchmarks).
find_package(benchmark QUIET)
file(GLOB SCA_BENCHMARK_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/test/benchmark/*.cpp)
if(benchmark_FOUND AND SCA_BENCHMARK_SOURCES)
  add_executable(sca_benchmarks ${SCA_BENCHMARK_SOURCES})
  target_link_libraries(sca_benchmarks sca_algorithms sca_simulation benchmark::benchmark)
  target_compile_definitions(sca_benchmarks PRIVATE SCA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(sca_benchmarks PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
endif()

# ---------------------------------------------------------------------------------------------
# Tests.
if(CATKIN_ENABLE_TESTING)
  find_package(orocos_kdl REQUIRED)
  find_package(kdl_parser REQUIRED)
  find_package(rostest REQUIRED)

  # Unit tests of the core, no ROS master: one gtest per test/unit/*_test.cpp.
  file(GLOB SCA_UNIT_TESTS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/test/unit/*_test.cpp)
  foreach(test_source ${SCA_UNIT_TESTS})
    get_filename_component(test_name ${test_source} NAME_WE)
    catkin_add_gtest(${test_name} ${test_source})
    target_link_libraries(${test_name} sca_algorithms sca_simulation sca_experiments sca_fitting
      ${kdl_parser_LIBRARIES} ${orocos_kdl_LIBRARIES})
    target_include_directories(${test_name} SYSTEM PRIVATE ${kdl_parser_INCLUDE_DIRS}
      ${orocos_kdl_INCLUDE_DIRS})
    target_compile_definitions(${test_name} PRIVATE SCA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endforeach()

  # Integration tests: every test/integration/*.test; where test/integration/NAME.cpp exists it
  # is the gtest node of NAME.test. A .test without one runs another test's node (e.g.
  # avoidance_fig6_standalone.test) or a python test node (test/integration/*.py, executable,
  # found by rostest in the package): it depends on every gtest node and the tools.
  file(GLOB SCA_ROSTESTS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/test/integration/*.test)
  set(SCA_TEST_NODES)
  foreach(rostest_file ${SCA_ROSTESTS})
    get_filename_component(test_name ${rostest_file} NAME_WE)
    if(EXISTS ${PROJECT_SOURCE_DIR}/test/integration/${test_name}.cpp)
      add_rostest_gtest(${test_name}_node test/integration/${test_name}.test
        test/integration/${test_name}.cpp)
      target_link_libraries(${test_name}_node sca_ros sca_simulation sca_experiments)
      target_compile_definitions(${test_name}_node PRIVATE SCA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
      add_dependencies(${test_name}_node sca_nodelets sca_sim_nodelets sca_benchmark)
      list(APPEND SCA_TEST_NODES ${test_name}_node)
    endif()
  endforeach()
  set(SCA_TOOLS)
  foreach(tool_source ${SCA_TOOL_SOURCES})
    get_filename_component(tool ${tool_source} NAME_WE)
    list(APPEND SCA_TOOLS ${tool})
  endforeach()
  foreach(rostest_file ${SCA_ROSTESTS})
    get_filename_component(test_name ${rostest_file} NAME_WE)
    if(NOT EXISTS ${PROJECT_SOURCE_DIR}/test/integration/${test_name}.cpp)
      add_rostest(test/integration/${test_name}.test DEPENDENCIES ${SCA_TEST_NODES} ${SCA_TOOLS})
    endif()
  endforeach()
endif()
