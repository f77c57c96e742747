<!-- The simulator alone, free-running, for rostopic, rosbag, rviz and teleop:
       roslaunch drl_nav sim.launch world:=cluttered
     Parameters: config/sim.yaml; any of them can be overridden with the args below. -->
<launch>
  <arg name="loopback" default="true" doc="every node's sockets on 127.0.0.1 only (README, Security)"/>
  <env if="$(arg loopback)" name="LD_PRELOAD" value="libdrl_nav_loopback.so"/>
  <arg name="world" default="cluttered" doc="name in worlds/ or path to an SDF file"/>
  <arg name="world_strict" default="false" doc="true: every element of the world the simulator skips (a mesh it cannot read, an unsupported geometry, a model that is not static) stops it with the list; false: each is a warning naming the file, model and element"/>
  <arg name="real_time_factor" default="1.0" doc="0: as fast as possible"/>
  <arg name="lockstep" default="false" doc="true: time advances only through the ~step service (training); false: free-running on the wall clock"/>
  <arg name="seed" default="0" doc="seeds every random draw of the simulator (noise, boxes, movers)"/>
  <arg name="publish_cloud" default="true" doc="publish the 16-ring /velodyne_points"/>
  <arg name="rviz" default="false" doc="rviz with rviz/sim.rviz"/>

  <param name="/use_sim_time" value="true"/>
  <param name="robot_description" textfile="$(find drl_nav)/urdf/p3dx.urdf"/>

  <node pkg="drl_nav" type="sim_node" name="sim" output="screen" required="true">
    <rosparam command="load" file="$(find drl_nav)/config/sim.yaml"/>
    <param name="world" value="$(arg world)"/>
    <param name="world_strict" value="$(arg world_strict)"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
    <param name="lockstep" value="$(arg lockstep)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="lidar/publish_cloud" value="$(arg publish_cloud)"/>
  </node>

  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher"/>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find drl_nav)/rviz/sim.rviz"/>
</launch>
