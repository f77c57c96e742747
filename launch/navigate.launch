<!-- A trained policy driving a robot to goals from rviz's 2D Nav Goal and from the move_base action:
       roslaunch drl_nav navigate.launch policy:=<run dir>                  # on a robot: its driver publishes
                                                                            # scan (or a cloud), odom and tf
       roslaunch drl_nav navigate.launch sim:=true world:=sparse rviz:=true  # the free-running simulator
                                                                            # standing in for the robot
     Safety layer and goal limits: config/navigate.yaml. -->
<launch>
  <arg name="loopback" default="true" doc="every node's sockets on 127.0.0.1 only (README, Security); false on a robot whose nodes run on several machines"/>
  <env if="$(arg loopback)" name="LD_PRELOAD" value="libdrl_nav_loopback.so"/>
  <arg name="policy" default="$(find drl_nav)/results/grids/rest/sac_dense_s1" doc="a run directory (its selected agent) or a checkpoint"/>
  <arg name="config" default="$(find drl_nav)/config/navigate.yaml" doc="the safety layer's and the goals' limits, or a file of the fields it changes"/>
  <arg name="input" default="" doc="scan (sensor_msgs/LaserScan on scan) or cloud (sensor_msgs/PointCloud2 on velodyne_points); empty: the source of the run's state"/>
  <arg name="guidance" default="" doc="direct or path (the goal along the plan on the mapper's grid, which needs mapper:=true); empty: as the run was trained"/>
  <arg name="mapper" default="false" doc="start the grid SLAM mapper (map -> odom, /dynamic_map): goals in map, path guidance"/>
  <arg name="sim" default="false" doc="start the free-running simulator as the robot (sim time)"/>
  <arg name="world" default="sparse" doc="sim:=true: a name in worlds/ or a path to an SDF file"/>
  <arg name="world_strict" default="false" doc="true: every element of the world the simulator skips (a mesh it cannot read, an unsupported geometry, a model that is not static) stops it with the list; false: each is a warning naming the file, model and element"/>
  <arg name="real_time_factor" default="1.0" doc="sim:=true: the simulator's speed against the wall clock"/>
  <arg name="scan" default="scan" doc="the LaserScan topic"/>
  <arg name="cloud" default="velodyne_points" doc="the PointCloud2 topic"/>
  <arg name="odom" default="odom" doc="the nav_msgs/Odometry topic: its age is checked by the safety layer"/>
  <arg name="cmd_vel" default="cmd_vel" doc="where the commands go"/>
  <arg name="control_period" default="0.1" doc="s between commands: the period the policy was trained at"/>
  <arg name="rviz" default="false" doc="rviz with the robot model, the scan, the map and the 2D Nav Goal tool"/>

  <param name="/use_sim_time" value="$(arg sim)"/>
  <group if="$(arg sim)">
    <param name="robot_description" textfile="$(find drl_nav)/urdf/p3dx.urdf"/>
    <node pkg="drl_nav" type="sim_node" name="sim" required="true">
      <rosparam command="load" file="$(find drl_nav)/config/sim.yaml"/>
      <param name="world" value="$(arg world)"/>
      <param name="world_strict" value="$(arg world_strict)"/>
      <param name="real_time_factor" value="$(arg real_time_factor)"/>
    </node>
    <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher"/>
  </group>
  <include if="$(arg mapper)" file="$(find drl_nav)/launch/mapping.launch">
    <arg name="loopback" value="$(arg loopback)"/>
  </include>
  <node pkg="drl_nav" type="navigate" name="navigator" output="screen" required="true">
    <param name="policy" value="$(arg policy)"/>
    <param name="config" value="$(arg config)"/>
    <param name="input" value="$(arg input)"/>
    <param name="guidance" value="$(arg guidance)"/>
    <param name="control_period" value="$(arg control_period)"/>
    <remap from="scan" to="$(arg scan)"/>
    <remap from="velodyne_points" to="$(arg cloud)"/>
    <remap from="odom" to="$(arg odom)"/>
    <remap from="cmd_vel" to="$(arg cmd_vel)"/>
  </node>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find drl_nav)/rviz/navigate.rviz"/>
</launch>
