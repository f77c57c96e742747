cmake_minimum_required(VERSION 3.10)
project(drl_nav)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

find_package(catkin REQUIRED COMPONENTS
  roscpp roslib std_msgs geometry_msgs sensor_msgs nav_msgs rosgraph_msgs tf2 tf2_ros tf2_msgs visualization_msgs
  message_generation)
# The world loader is written against sdformat 12's API (Debian 12: libsdformat12-dev). Ubuntu 20.04's Noetic has
# sdformat 9 with Gazebo 11, whose API differs: stop with what to install rather than fail in the compiler.
find_package(sdformat12 QUIET)
if(NOT sdformat12_FOUND)
  set(DRL_NAV_OTHER_SDFORMAT "none")
  foreach(v 9 10 11 13 14)
    find_package(sdformat${v} QUIET)
    if(sdformat${v}_FOUND)
      set(DRL_NAV_OTHER_SDFORMAT "sdformat ${v}")
      break()
    endif()
  endforeach()
  message(FATAL_ERROR "drl_nav needs sdformat 12 (found: ${DRL_NAV_OTHER_SDFORMAT}). Debian 12: apt-get install "
    "libsdformat12-dev; Ubuntu 20.04: libsdformat12-dev from packages.osrfoundation.org (it installs beside "
    "Gazebo 11's sdformat 9)")
endif()
find_package(octomap REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED ode)
pkg_check_modules(YAMLCPP REQUIRED yaml-cpp)
# Mesh collisions (.dae, .stl, .obj): Debian's libassimp-dev, rosdep key assimp.
pkg_check_modules(ASSIMP REQUIRED assimp)

catkin_python_setup()

add_message_files(DIRECTORY msg FILES StepObservation.msg MapGain.msg EpisodeEvent.msg MovingObstacle.msg
  MovingObstacles.msg)
add_service_files(DIRECTORY srv FILES Step.srv Reset.srv ResetMapper.srv SaveMap.srv)
generate_messages(DEPENDENCIES std_msgs geometry_msgs)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES drl_nav_geometry drl_nav_sim_core drl_nav_mapper_core drl_nav_planner_core
  CATKIN_DEPENDS roscpp std_msgs geometry_msgs sensor_msgs nav_msgs message_runtime)

include_directories(include ${catkin_INCLUDE_DIRS} ${ODE_INCLUDE_DIRS} ${YAMLCPP_INCLUDE_DIRS} ${ASSIMP_INCLUDE_DIRS})

# ROS-free geometry shared by the simulator and the mapper.
add_library(drl_nav_geometry src/sim_core/geometry.cpp src/sim_core/trimesh.cpp)

# ROS-free simulator core: worlds, physics, ray casting.
add_library(drl_nav_sim_core
  src/sim_core/world.cpp
  src/sim_core/world_movers.cpp
  src/sim_core/episodes.cpp
  src/sim_core/movers.cpp
  src/sim_core/lidar.cpp
  src/sim_core/mesh_io.cpp
  src/sim_core/simulator.cpp)
target_link_libraries(drl_nav_sim_core drl_nav_geometry sdformat12::sdformat12 ${ODE_LIBRARIES} ${YAMLCPP_LIBRARIES}
  ${ASSIMP_LIBRARIES})
target_compile_definitions(drl_nav_sim_core PRIVATE DRL_NAV_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")

# ROS-free mapper core: log-odds grid, scan matcher, gain counting, OctoMap, map files.
add_library(drl_nav_mapper_core
  src/mapper_core/grid.cpp
  src/mapper_core/mapper.cpp
  src/mapper_core/ndt.cpp
  src/mapper_core/octo.cpp
  src/mapper_core/map_io.cpp)
target_include_directories(drl_nav_mapper_core PUBLIC ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(drl_nav_mapper_core drl_nav_geometry ${OCTOMAP_LIBRARIES})

# ROS-free planner core: the global potential's Dijkstra, loaded by drl_nav.planning.core through ctypes (so
# SHARED whatever BUILD_SHARED_LIBS says). No fused multiply-add: the weights must round as numpy's do.
add_library(drl_nav_planner_core SHARED src/planner_core/planner_core.cpp)
target_compile_options(drl_nav_planner_core PRIVATE -ffp-contract=off)

# The mapper scored against the simulator's ground truth, without ROS.
add_library(drl_nav_mapper_eval src/mapper_core/evaluation.cpp)
target_link_libraries(drl_nav_mapper_eval drl_nav_mapper_core drl_nav_sim_core)
add_executable(mapper_eval src/mapper_core/mapper_eval_main.cpp)
target_link_libraries(mapper_eval drl_nav_mapper_eval)

# Shared by the ROS wrappers: parameter reading with defaults and checks.
add_library(drl_nav_ros_common src/ros_common/ros_params.cpp)
target_link_libraries(drl_nav_ros_common ${catkin_LIBRARIES})

# ROS wrapper and its main.
add_library(drl_nav_sim_ros src/sim_node/sim_ros.cpp src/sim_node/step_socket.cpp)
target_link_libraries(drl_nav_sim_ros drl_nav_sim_core drl_nav_ros_common ${catkin_LIBRARIES})
add_dependencies(drl_nav_sim_ros ${PROJECT_NAME}_generate_messages_cpp)
add_executable(sim_node src/sim_node/main.cpp)
target_link_libraries(sim_node drl_nav_sim_ros)

add_library(drl_nav_mapper_ros src/mapper_node/mapper_ros.cpp)
target_link_libraries(drl_nav_mapper_ros drl_nav_mapper_core drl_nav_ros_common ${catkin_LIBRARIES})
add_dependencies(drl_nav_mapper_ros ${PROJECT_NAME}_generate_messages_cpp)
add_executable(mapper_node src/mapper_node/main.cpp)
target_link_libraries(mapper_node drl_nav_mapper_ros)

# Preloaded into every node the launches start: wildcard binds (roscpp's XML-RPC server) go to loopback.
add_library(drl_nav_loopback SHARED src/loopback/loopback_bind.cpp)
target_link_libraries(drl_nav_loopback ${CMAKE_DL_LIBS})

# Core benchmark, without ROS.
add_executable(sim_core_bench src/sim_core/bench_main.cpp)
target_link_libraries(sim_core_bench drl_nav_sim_core)
add_executable(make_episodes src/sim_core/make_episodes_main.cpp)
target_link_libraries(make_episodes drl_nav_sim_core)
add_executable(world_footprint src/sim_core/world_footprint_main.cpp)
target_link_libraries(world_footprint drl_nav_sim_core)

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  catkin_add_gtest(test_sim_core
    tests/gtest/test_geometry.cpp
    tests/gtest/test_world.cpp
    tests/gtest/test_simulator.cpp
    tests/gtest/test_movers.cpp
    tests/gtest/test_meshes.cpp
    tests/gtest/main.cpp
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  target_link_libraries(test_sim_core drl_nav_sim_core)
  target_compile_definitions(test_sim_core PRIVATE DRL_NAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  catkin_add_gtest(test_mapper_core tests/gtest/test_mapper.cpp tests/gtest/main.cpp
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  target_link_libraries(test_mapper_core drl_nav_mapper_eval)
  target_compile_definitions(test_mapper_core PRIVATE DRL_NAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  catkin_add_gtest(test_planner_core tests/gtest/test_planner.cpp tests/gtest/main.cpp)
  target_link_libraries(test_planner_core drl_nav_planner_core)
  add_rostest(tests/rostest/sim_lockstep.test)
  add_rostest(tests/rostest/sim_free.test)
  add_rostest(tests/rostest/sim_movers.test)
  add_rostest(tests/rostest/mapper_lockstep.test)
endif()

# The install space (catkin_make install): the nodes, the tools, the libraries they load (the planner core is
# loaded by name through ctypes from install/lib, which install/setup.bash puts on the library path), the Python
# entry points (with their shebangs resolved) and every file the launches and nodes read. The package's folders in
# catkin_ws/src/drl_nav are links to the top level, which install() would copy as (dangling) links: the files are
# installed from where the links point.
get_filename_component(DRL_NAV_ROOT ${CMAKE_CURRENT_LIST_FILE} REALPATH)
get_filename_component(DRL_NAV_ROOT ${DRL_NAV_ROOT} DIRECTORY)
install(TARGETS sim_node mapper_node mapper_eval sim_core_bench make_episodes world_footprint
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(TARGETS drl_nav_geometry drl_nav_sim_core drl_nav_mapper_core drl_nav_planner_core drl_nav_mapper_eval
                drl_nav_ros_common drl_nav_sim_ros drl_nav_mapper_ros drl_nav_loopback
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_GLOBAL_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(DIRECTORY ${DRL_NAV_ROOT}/include/drl_nav/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
file(GLOB DRL_NAV_SCRIPTS ${DRL_NAV_ROOT}/scripts/*)
catkin_install_python(PROGRAMS ${DRL_NAV_SCRIPTS} DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(FILES ${DRL_NAV_ROOT}/package.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY ${DRL_NAV_ROOT}/config ${DRL_NAV_ROOT}/launch ${DRL_NAV_ROOT}/models ${DRL_NAV_ROOT}/rviz
                  ${DRL_NAV_ROOT}/urdf ${DRL_NAV_ROOT}/worlds DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
# The grids the launches default to; the pilots stay in the repository.
install(DIRECTORY ${DRL_NAV_ROOT}/results/grids DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/results)
