<?xml version="1.0"?>
<package format="2">
  <name>drl_nav</name>
  <version>0.1.0</version>
  <description>
    Deep reinforcement learning navigation for a simulated Pioneer 3-DX with a
    Velodyne-like LiDAR: an ODE simulator node that replaces Gazebo, a grid
    SLAM mapper, SAC/TD3/DDPG trainers and the evaluation of thesis chapter 4.
  </description>
  <maintainer email="dev@drl-nav.invalid">drl_nav developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>roscpp</depend>
  <depend>roslib</depend>
  <depend>rospy</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>octomap</depend>
  <!-- rosdep keys: ODE is opende; sdformat 12 (CMakeLists.txt says so where it finds an older one) -->
  <depend>opende</depend>
  <depend>sdformat</depend>
  <depend>yaml-cpp</depend>
  <depend>assimp</depend>
  <exec_depend>message_runtime</exec_depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>actionlib</exec_depend>
  <exec_depend>actionlib_msgs</exec_depend>
  <exec_depend>move_base_msgs</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>roslaunch</exec_depend>
  <exec_depend>rostopic</exec_depend>
  <exec_depend>rosservice</exec_depend>
  <exec_depend>rviz</exec_depend>
  <exec_depend>python3-rospkg</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-pytorch-pip</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>gtest</test_depend>
  <test_depend>python3-pytest</test_depend>
</package>
